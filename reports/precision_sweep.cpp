// Aggregation and formatting of the precision-sweep report (see precision_sweep.h).
#include "reports/precision_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "conformance/runner/case_report.h"

namespace mpshade::reports {

namespace {

using conformance::CaseResult;
using testfile::Metric;

const std::string all_categories = "(all)";

std::string number(double value) {
  if (value == 0) return "0";
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string precision_text(Precision precision) { return std::string(precision_name(precision)); }

nlohmann::json quantiles_json(const Quantiles& q) {
  return {{"count", q.count}, {"median", q.median}, {"p95", q.p95}, {"max", q.max}};
}

nlohmann::json row_json(const SweepRow& row) {
  return {{"category", row.category},
          {"precision", precision_text(row.precision)},
          {"cases", row.cases},
          {"pass", row.counts[0]},
          {"expected_divergence", row.counts[1]},
          {"fail", row.counts[2]},
          {"error", row.counts[3]},
          {"passes", row.passes},
          {"pixels_filled", row.pixels_filled},
          {"gpu_ms", row.gpu_milliseconds},
          {"render_ms", row.render_milliseconds},
          {"gpu_time_relative_to_fp32", row.gpu_time_relative_to_fp32},
          {"flip_mean", quantiles_json(row.flip)},
          {"max_abs", quantiles_json(row.max_abs)},
          {"mean_abs", quantiles_json(row.mean_abs)},
          {"stored_max_abs", quantiles_json(row.stored_max_abs)},
          {"non_finite_cases", row.non_finite_cases}};
}

}  // namespace

PrecisionSweep summarise_sweep(const std::vector<CaseResult>& results, int worst_count) {
  PrecisionSweep sweep;
  std::set<Precision> precisions;
  std::map<std::string, std::set<Precision>> precisions_of_test;
  for (const CaseResult& result : results) {
    precisions.insert(result.precision);
    precisions_of_test[result.test_id].insert(result.precision);
  }
  sweep.precisions.assign(precisions.begin(), precisions.end());
  std::sort(sweep.precisions.begin(), sweep.precisions.end(),
            [](Precision a, Precision b) { return static_cast<int>(a) < static_cast<int>(b); });
  sweep.tests = static_cast<int>(precisions_of_test.size());

  struct Accumulator {
    SweepRow row;
    std::vector<double> flip, max_abs, mean_abs, stored_max_abs;
    double paired_gpu_milliseconds = 0;
  };
  std::map<std::pair<std::string, int>, Accumulator> rows;  // (category, precision)
  std::map<int, std::vector<LossyCase>> losses;             // by precision
  for (const CaseResult& result : results) {
    const bool paired = precisions_of_test[result.test_id].size() == precisions.size();
    for (const std::string& category : {conformance::category_of(result.test_id), all_categories}) {
      Accumulator& into = rows[{category, static_cast<int>(result.precision)}];
      SweepRow& row = into.row;
      row.category = category;
      row.precision = result.precision;
      ++row.cases;
      ++row.counts[static_cast<std::size_t>(result.status)];
      row.passes += result.pass_count;
      row.pixels_filled += result.pixels_filled;
      row.gpu_milliseconds += result.gpu_milliseconds;
      row.render_milliseconds += result.render_milliseconds;
      if (paired) into.paired_gpu_milliseconds += result.gpu_milliseconds;
      if (!result.evaluation) continue;
      const auto& metrics = result.evaluation->metrics;
      auto note = [&](Metric metric, std::vector<double>& values) {
        auto found = metrics.find(metric);
        if (found != metrics.end() && std::isfinite(found->second)) values.push_back(found->second);
      };
      note(Metric::flip_mean, into.flip);
      note(Metric::max_abs, into.max_abs);
      note(Metric::mean_abs, into.mean_abs);
      note(Metric::stored_max_abs, into.stored_max_abs);
      const metrics::NonFiniteCensus& census = result.evaluation->census;
      if (census.test_nan + census.test_inf > 0) ++row.non_finite_cases;
    }
    if (result.evaluation) {
      const auto& metrics = result.evaluation->metrics;
      auto value = [&](Metric metric) {
        auto found = metrics.find(metric);
        return found == metrics.end() ? 0.0 : found->second;
      };
      losses[static_cast<int>(result.precision)].push_back({result.test_id, result.precision, result.status,
                                                            value(Metric::flip_mean), value(Metric::max_abs),
                                                            result.pass_count});
    }
  }
  for (auto& [key, into] : rows) {
    into.row.flip = quantiles_of(into.flip);
    into.row.max_abs = quantiles_of(into.max_abs);
    into.row.mean_abs = quantiles_of(into.mean_abs);
    into.row.stored_max_abs = quantiles_of(into.stored_max_abs);
    auto fp32 = rows.find({key.first, static_cast<int>(Precision::fp32)});
    if (fp32 != rows.end() && fp32->second.paired_gpu_milliseconds > 0)
      into.row.gpu_time_relative_to_fp32 = into.paired_gpu_milliseconds / fp32->second.paired_gpu_milliseconds;
  }
  for (Precision precision : sweep.precisions) {
    sweep.totals.push_back(rows.at({all_categories, static_cast<int>(precision)}).row);
    std::vector<LossyCase>& mine = losses[static_cast<int>(precision)];
    std::stable_sort(mine.begin(), mine.end(), [](const LossyCase& a, const LossyCase& b) { return a.flip > b.flip; });
    for (std::size_t i = 0; i < mine.size() && static_cast<int>(i) < worst_count; ++i)
      sweep.largest_losses.push_back(mine[i]);
  }
  for (const auto& [key, into] : rows)
    if (key.first != all_categories) sweep.categories.push_back(into.row);
  return sweep;
}

std::string sweep_markdown(const PrecisionSweep& sweep, const std::string& corpus) {
  std::string out =
      "# Precision sweep\n\nCorpus `" + corpus + "`: " + std::to_string(sweep.tests) +
      " tests. Errors are against the fp64 reference (medians and 95th percentiles by nearest rank "
      "over the rendered cases); GPU time is GL_TIME_ELAPSED summed over the passes of the one (cold) frame "
      "each case renders, relative to fp32 over the tests run at every precision of the sweep: a cost "
      "comparison, not a frame rate (warm frame rates: `mpshade render --frames N --stats`, "
      "perf/shader_frame_benchmark).\n\n";
  out += "## What each precision costs and loses\n\n";
  out +=
      "| precision | cases | pass | divergence | fail | error | passes | MPix filled | GPU ms | GPU vs fp32 | "
      "FLIP median | FLIP p95 | FLIP max | max-abs median | max-abs p95 | stored-max-abs p95 | non-finite cases |\n";
  out += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const SweepRow& row : sweep.totals) {
    out += "| " + precision_text(row.precision) + " | " + std::to_string(row.cases) + " | " +
           std::to_string(row.counts[0]) + " | " + std::to_string(row.counts[1]) + " | " +
           std::to_string(row.counts[2]) + " | " + std::to_string(row.counts[3]) + " | " + std::to_string(row.passes) +
           " | " + number(static_cast<double>(row.pixels_filled) / 1e6) + " | " + number(row.gpu_milliseconds) + " | " +
           number(row.gpu_time_relative_to_fp32) + " | " + number(row.flip.median) + " | " + number(row.flip.p95) +
           " | " + number(row.flip.max) + " | " + number(row.max_abs.median) + " | " + number(row.max_abs.p95) + " | " +
           number(row.stored_max_abs.p95) + " | " + std::to_string(row.non_finite_cases) + " |\n";
  }
  out += "\n## Per category\n\n";
  out +=
      "| category | precision | cases | fail | passes | GPU ms | GPU vs fp32 | FLIP median | FLIP p95 | max-abs median "
      "| max-abs p95 |\n";
  out += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const SweepRow& row : sweep.categories) {
    out += "| " + row.category + " | " + precision_text(row.precision) + " | " + std::to_string(row.cases) + " | " +
           std::to_string(row.counts[2] + row.counts[3]) + " | " + std::to_string(row.passes) + " | " +
           number(row.gpu_milliseconds) + " | " + number(row.gpu_time_relative_to_fp32) + " | " +
           number(row.flip.median) + " | " + number(row.flip.p95) + " | " + number(row.max_abs.median) + " | " +
           number(row.max_abs.p95) + " |\n";
  }
  out += "\n## Largest losses (highest mean FLIP per precision)\n\n";
  out += "| precision | test | status | FLIP | max-abs | passes |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const LossyCase& loss : sweep.largest_losses) {
    out += "| " + precision_text(loss.precision) + " | " + loss.test_id + " | " +
           std::string(conformance::case_status_name(loss.status)) + " | " + number(loss.flip) + " | " +
           number(loss.max_abs) + " | " + std::to_string(loss.passes) + " |\n";
  }
  return out;
}

nlohmann::json sweep_json(const PrecisionSweep& sweep, const std::string& corpus) {
  nlohmann::json totals = nlohmann::json::array(), categories = nlohmann::json::array(),
                 losses = nlohmann::json::array(), precisions = nlohmann::json::array();
  for (Precision precision : sweep.precisions) precisions.push_back(precision_text(precision));
  for (const SweepRow& row : sweep.totals) totals.push_back(row_json(row));
  for (const SweepRow& row : sweep.categories) categories.push_back(row_json(row));
  for (const LossyCase& loss : sweep.largest_losses)
    losses.push_back({{"test", loss.test_id},
                      {"precision", precision_text(loss.precision)},
                      {"status", std::string(conformance::case_status_name(loss.status))},
                      {"flip_mean", loss.flip},
                      {"max_abs", loss.max_abs},
                      {"passes", loss.passes}});
  return {{"corpus", corpus}, {"tests", sweep.tests},     {"precisions", precisions},
          {"totals", totals}, {"categories", categories}, {"largest_losses", losses}};
}

}  // namespace mpshade::reports
