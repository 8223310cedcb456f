// The sweep report's data, CSV, Markdown advice and page (see sweep_report.h).
#include "reports/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <string>

#include "core/support/output_file.h"
#include "reports/chart_js.h"
#include "reports/sweep_page_assets.h"

namespace mpshade::reports {

namespace {

using conformance::CaseResult;

std::string number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string percent(double part, double whole) {
  if (whole <= 0) return "–";
  // Whole percents, one decimal below 10 % (so that 10 of 2157 does not read as 0 %).
  const double value = 100.0 * part / whole;
  char text[32];
  std::snprintf(text, sizeof text, std::fabs(value) < 10 && value != 0 ? "%.1f %%" : "%.0f %%", value);
  return text;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// JSON has no NaN or infinity: they are written as null (an identical image's PSNR, say).
nlohmann::json finite_or_null(double value) { return std::isfinite(value) ? nlohmann::json(value) : nullptr; }

nlohmann::json point_json(const ConfigurationPoint& point) {
  return {{"label", point.label},
          {"precision", std::string(precision_name(point.configuration.precision))},
          {"lut_size", point.configuration.lut_size},
          {"cost_model", std::string(select::cost_model_name(point.configuration.cost_model))},
          {"target", point.configuration.target},
          {"folded_into", point.folded_into},
          {"status", std::string(conformance::case_status_name(point.status))},
          {"rendered", point.rendered},
          {"adequate", point.adequate},
          {"flip_mean", finite_or_null(point.flip_mean)},
          {"flip_max", finite_or_null(point.flip_max)},
          {"max_abs", finite_or_null(point.max_abs)},
          {"psnr", finite_or_null(point.psnr)},
          {"ulp_max", finite_or_null(point.ulp_max)},
          {"result_nan", point.result_nan},
          {"result_inf", point.result_inf},
          {"non_finite_failures", point.non_finite_failures},
          {"time_ms", finite_or_null(point.time_ms)},
          {"passes", point.passes},
          {"pixels_filled", point.pixels_filled},
          {"memory_bytes", point.memory_bytes}};
}

nlohmann::json optional_index(const std::optional<std::size_t>& index) {
  return index ? nlohmann::json(*index) : nlohmann::json(nullptr);
}

}  // namespace

double round_to_binary16(double value) {
  if (!std::isfinite(value) || value == 0) return value;
  const double magnitude = std::fabs(value);
  // 65504 is the largest binary16; halfway to the next exponent's first value (65536) rounds up to infinity.
  if (magnitude >= 65520) return std::copysign(std::numeric_limits<double>::infinity(), value);
  // The spacing of binary16 values around `magnitude`: 2^-24 among subnormals (below 2^-14), else 2^(e−10).
  int exponent = std::ilogb(magnitude);
  double spacing = std::ldexp(1.0, std::max(exponent, -14) - 10);
  return std::copysign(std::nearbyint(magnitude / spacing) * spacing, value);  // nearest, ties to even
}

double ieee_expectation(Precision precision, double written, bool additive) {
  switch (precision) {
    case Precision::rgba8: {
      auto unorm8 = [](double v) { return std::isnan(v) ? 0.0 : std::nearbyint(std::clamp(v, 0.0, 1.0) * 255) / 255; };
      double stored = unorm8(written);
      return additive ? unorm8(stored + stored) : stored;
    }
    case Precision::fp16: {
      double stored = round_to_binary16(written);
      return additive ? round_to_binary16(stored + stored) : stored;
    }
    case Precision::fp32: {
      float stored = static_cast<float>(written);
      return additive ? static_cast<double>(stored + stored) : static_cast<double>(stored);
    }
  }
  return written;
}

std::vector<GalleryEntry> worst_offenders(const SweepAdvice& advice, int count) {
  std::vector<GalleryEntry> entries;
  for (const TestAdvice& test : advice.tests) {
    const ConfigurationPoint* worst = nullptr;
    for (const ConfigurationPoint& point : test.points)
      if (point.rendered && point.folded_into.empty() && std::isfinite(point.flip_mean) &&
          point.status != conformance::CaseStatus::expected_divergence &&
          (!worst || point.flip_mean > worst->flip_mean))
        worst = &point;
    if (!worst) continue;
    GalleryEntry entry;
    entry.test_id = test.test_id;
    entry.configuration = worst->configuration;
    entry.status = worst->status;
    entry.flip_mean = worst->flip_mean;
    entry.max_abs = worst->max_abs;
    entries.push_back(entry);
  }
  // Highest FLIP first; equal FLIP in test order, so that the same results give the same gallery.
  std::stable_sort(entries.begin(), entries.end(),
                   [](const GalleryEntry& a, const GalleryEntry& b) { return a.flip_mean > b.flip_mean; });
  if (entries.size() > static_cast<std::size_t>(std::max(count, 0))) entries.resize(static_cast<std::size_t>(count));
  return entries;
}

nlohmann::json sweep_report_json(const SweepReport& report) {
  const SweepProvenance& provenance = report.provenance;
  nlohmann::json json;
  json["generator"] = "mpshade sweep";
  json["provenance"] = {{"version", provenance.version},          {"commit", provenance.commit},
                        {"machine", provenance.machine},          {"gl_renderer", provenance.gl_renderer},
                        {"command", provenance.command},          {"options", provenance.options},
                        {"started", provenance.started},          {"wall_seconds", provenance.wall_seconds},
                        {"load_average", provenance.load_average}};
  json["budget"] = report.budget;
  json["time_tolerance"] = report.time_tolerance;
  nlohmann::json categories = nlohmann::json::array();
  for (const CategoryAdvice& category : report.advice.categories)
    categories.push_back({{"category", category.category},
                          {"tests", category.tests},
                          {"rgba8", category.cheapest_precision[0]},
                          {"fp16", category.cheapest_precision[1]},
                          {"fp32", category.cheapest_precision[2]},
                          {"without_adequate", category.without_adequate},
                          {"targets", category.cheapest_target},
                          {"compared", category.compared},
                          {"chosen_ms", category.chosen_ms},
                          {"fp32_ms", category.fp32_ms},
                          {"chosen_bytes", category.chosen_bytes},
                          {"fp32_bytes", category.fp32_bytes}});
  json["categories"] = std::move(categories);
  json["targets"] = swept_targets(report.advice);
  nlohmann::json tests = nlohmann::json::array();
  for (const TestAdvice& test : report.advice.tests) {
    nlohmann::json points = nlohmann::json::array();
    for (const ConfigurationPoint& point : test.points) points.push_back(point_json(point));
    tests.push_back({{"test", test.test_id},
                     {"category", test.category},
                     {"cheapest", optional_index(test.cheapest)},
                     {"fp32", optional_index(test.fp32_baseline)},
                     {"pareto", test.pareto},
                     {"points", std::move(points)}});
  }
  json["tests"] = std::move(tests);
  nlohmann::json gallery = nlohmann::json::array();
  for (const GalleryEntry& entry : report.gallery)
    gallery.push_back({{"test", entry.test_id},
                       {"label", conformance::configuration_label(entry.configuration)},
                       {"status", std::string(conformance::case_status_name(entry.status))},
                       {"flip_mean", entry.flip_mean},
                       {"max_abs", finite_or_null(entry.max_abs)},
                       {"reference", entry.reference_png},
                       {"result", entry.result_png},
                       {"heatmap", entry.heatmap_png}});
  json["gallery"] = std::move(gallery);
  nlohmann::json extremes = nlohmann::json::array();
  for (const ExtremesRow& row : report.extremes) {
    nlohmann::json per_precision = nlohmann::json::array();
    for (std::size_t i = 0; i < all_precisions.size() && i < row.measured.size(); ++i) {
      double expected = ieee_expectation(all_precisions[i], row.written, row.additive);
      double measured = row.measured[i];
      // The GL reads back binary32: the expectation is compared as binary32 too (128/255 is not a float).
      bool same = (std::isnan(expected) && std::isnan(measured)) ||
                  static_cast<float>(expected) == static_cast<float>(measured);
      // Non-finite values as text: JSON has no NaN or infinity, and the table must show them.
      per_precision.push_back({{"precision", std::string(precision_name(all_precisions[i]))},
                               {"measured", number(measured)},
                               {"expected", number(expected)},
                               {"same", same}});
    }
    extremes.push_back({{"name", row.name}, {"values", std::move(per_precision)}});
  }
  json["extremes"] = std::move(extremes);
  return json;
}

std::string sweep_csv(const SweepReport& report) {
  std::string csv =
      "test,category,precision,lut_size,cost_model,target,folded_into,status,adequate,cheapest,pareto,flip_mean,flip_"
      "max,"
      "max_abs,psnr,ulp_max,result_nan,result_inf,non_finite_failures,passes,pixels_filled,memory_bytes,time_ms\n";
  for (const TestAdvice& test : report.advice.tests) {
    for (std::size_t i = 0; i < test.points.size(); ++i) {
      const ConfigurationPoint& point = test.points[i];
      bool on_front = std::find(test.pareto.begin(), test.pareto.end(), i) != test.pareto.end();
      auto metric = [&](double value) { return point.rendered ? number(value) : std::string(); };
      csv += csv_field(test.test_id) + "," + csv_field(test.category) + "," +
             std::string(precision_name(point.configuration.precision)) + "," +
             std::to_string(point.configuration.lut_size) + "," +
             std::string(select::cost_model_name(point.configuration.cost_model)) + "," +
             csv_field(point.configuration.target) + "," + csv_field(point.folded_into) + "," +
             std::string(conformance::case_status_name(point.status)) + "," + (point.adequate ? "1" : "0") + "," +
             (test.cheapest == i ? "1" : "0") + "," + (on_front ? "1" : "0") + "," + metric(point.flip_mean) + "," +
             metric(point.flip_max) + "," + metric(point.max_abs) + "," + metric(point.psnr) + "," +
             metric(point.ulp_max) + "," + std::to_string(point.result_nan) + "," + std::to_string(point.result_inf) +
             "," + std::to_string(point.non_finite_failures) + "," + std::to_string(point.passes) + "," +
             std::to_string(point.pixels_filled) + "," + std::to_string(point.memory_bytes) + "," +
             number(point.time_ms) + "\n";
    }
  }
  return csv;
}

std::set<std::string> swept_targets(const SweepAdvice& advice) {
  std::set<std::string> targets;
  for (const TestAdvice& test : advice.tests)
    for (const ConfigurationPoint& point : test.points) targets.insert(point.configuration.target);
  return targets;
}

std::string advice_markdown(const SweepAdvice& advice, const std::string& budget, double time_tolerance) {
  std::string text =
      "\n## Cheapest adequate precision\n\nAdequate: meets " + budget +
      ". Cheapest: the fastest adequate configuration (warm frames), the lowest precision among those "
      "within " +
      (time_tolerance >= 1e6 ? std::string("any factor (timings ignored)") : percent(time_tolerance, 1)) +
      " of it. Saved: time and memory of the choice against always fp32, over the tests "
      "with a choice.\n\n| category | tests | rgba8 | fp16 | fp32 | none adequate | time saved | "
      "memory saved |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const CategoryAdvice& category : advice.categories) {
    auto share = [&](int count) { return std::to_string(count) + " (" + percent(count, category.tests) + ")"; };
    text += "| " + category.category + " | " + std::to_string(category.tests) + " | " +
            share(category.cheapest_precision[0]) + " | " + share(category.cheapest_precision[1]) + " | " +
            share(category.cheapest_precision[2]) + " | " + share(category.without_adequate) + " | " +
            percent(category.fp32_ms - category.chosen_ms, category.fp32_ms) + " | " +
            percent(static_cast<double>(category.fp32_bytes - category.chosen_bytes),
                    static_cast<double>(category.fp32_bytes)) +
            " |\n";
  }
  // Over several targets, the same count by the target of each test's cheapest adequate configuration.
  const std::set<std::string> targets = swept_targets(advice);
  if (targets.size() < 2) return text;
  text +=
      "\n## Cheapest adequate target\n\nThe target of each test's cheapest adequate configuration (the same choice "
      "as above).\n\n| category | tests |";
  for (const std::string& target : targets) text += " " + target + " |";
  text += " none adequate |\n| --- | --- |";
  for (std::size_t k = 0; k <= targets.size(); ++k) text += " --- |";
  text += "\n";
  for (const CategoryAdvice& category : advice.categories) {
    auto share = [&](int count) { return std::to_string(count) + " (" + percent(count, category.tests) + ")"; };
    text += "| " + category.category + " | " + std::to_string(category.tests) + " |";
    for (const std::string& target : targets) {
      auto found = category.cheapest_target.find(target);
      text += " " + share(found == category.cheapest_target.end() ? 0 : found->second) + " |";
    }
    text += " " + share(category.without_adequate) + " |\n";
  }
  return text;
}

bool is_sweep_report_file(const std::string& name) {
  for (const char* fixed :
       {"precision_sweep.md", "precision_sweep.json", "chart.min.js", "data.js", "sweep.json", "sweep.csv", "images"})
    if (name == fixed) return true;
  for (const SweepPageAsset& asset : sweep_page_assets())
    if (name == asset.name) return true;
  return false;
}

std::string write_sweep_page(const SweepReport& report, const std::string& folder) {
  const ChartJs chart_js = read_chart_js();
  if (!chart_js.problem.empty()) return chart_js.problem;
  const nlohmann::json data = sweep_report_json(report);
  const std::filesystem::path root(folder);
  std::vector<std::pair<std::string, std::string>> files = {
      {"chart.min.js", chart_js.text},
      {"data.js", "window.MPSHADE_SWEEP = " + data.dump() + ";\n"},
      {"sweep.json", data.dump(1) + "\n"},
      {"sweep.csv", sweep_csv(report)}};
  for (const SweepPageAsset& asset : sweep_page_assets()) files.emplace_back(asset.name, asset.text);
  for (const auto& [name, text] : files)
    if (!write_text_file_atomically(root / name, text)) return "cannot write " + (root / name).string();
  return "";
}

}  // namespace mpshade::reports
