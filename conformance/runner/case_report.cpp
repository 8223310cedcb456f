// JSON, JUnit XML and the summary table of a conformance run (see case_report.h).
#include "conformance/runner/case_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include "core/support/input_file.h"

namespace mpshade::conformance {

namespace {

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        // XML 1.0 forbids most control characters; a shader diagnostic has none but tabs and newlines.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

}  // namespace

nlohmann::json run_json(const RunDocument& run) {
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseResult& result : run.cases) cases.push_back(case_json(result));
  nlohmann::json document = {{"corpus", run.corpus}, {"target", run.target}};
  if (!run.shard.empty()) document["shard"] = run.shard;
  document["cases"] = std::move(cases);
  return document;
}

std::variant<RunDocument, std::string> read_run_document(const std::string& path) {
  std::string text;  // a regular file under the input size limit only: never /dev/zero or a folder
  if (std::optional<std::string> unreadable = read_input_file(path, text))
    return "'" + path + "': cannot read the file: " + *unreadable;
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& failure) {
    return "'" + path + "': not the JSON of mpshade conform --json (" + failure.what() + ")";
  }
  RunDocument run;
  if (!document.is_object() || !document.contains("cases") || !document["cases"].is_array())
    return "'" + path + "': not the JSON of mpshade conform --json (field 'cases': missing or not an array)";
  try {
    if (document.contains("corpus")) run.corpus = document["corpus"].get<std::string>();
    if (document.contains("target")) run.target = document["target"].get<std::string>();
    if (document.contains("shard")) run.shard = document["shard"].get<std::string>();
  } catch (const std::exception& failure) {
    return "'" + path + "': field 'corpus', 'target' or 'shard': " + failure.what();
  }
  const nlohmann::json& cases = document["cases"];
  for (std::size_t i = 0; i < cases.size(); ++i) {
    try {
      run.cases.push_back(case_from_json(cases[i]));
    } catch (const std::exception& failure) {
      return "'" + path + "': field 'cases[" + std::to_string(i) + "]': " + failure.what();
    }
  }
  return run;
}

std::variant<std::vector<CaseResult>, std::string> merge_runs(const std::vector<std::string>& paths,
                                                              const std::vector<RunDocument>& runs) {
  std::map<std::pair<std::string, int>, std::size_t> source;  // case → index of the document holding it
  std::vector<CaseResult> merged;
  for (std::size_t d = 0; d < runs.size(); ++d) {
    for (const CaseResult& result : runs[d].cases) {
      auto [found, inserted] = source.emplace(std::make_pair(result.test_id, static_cast<int>(result.precision)), d);
      if (!inserted)
        return "case " + result.test_id + "/" + std::string(precision_name(result.precision)) + " is in both " +
               paths[found->second] + " and " + paths[d] + ": merge the results of disjoint shards only";
      merged.push_back(result);
    }
  }
  std::stable_sort(merged.begin(), merged.end(), [](const CaseResult& a, const CaseResult& b) {
    if (a.test_id != b.test_id) return a.test_id < b.test_id;
    return static_cast<int>(a.precision) < static_cast<int>(b.precision);
  });
  return merged;
}

nlohmann::json oracle_check_json(const OracleCheck& check) {
  // JSON has no infinity: a NaN/Inf class mismatch is written as null with "class_mismatch".
  nlohmann::json json = {{"bound", check.bound}, {"holds", check.holds()}};
  if (std::isfinite(check.error)) {
    json["error"] = check.error;
  } else {
    json["error"] = nullptr;
    json["class_mismatch"] = true;
  }
  if (check.x >= 0)
    json["worst"] = {{"x", check.x},
                     {"y", check.y},
                     {"channel", std::string(1, "RGBA"[check.channel])},
                     {"expected", std::isfinite(check.expected) ? nlohmann::json(check.expected) : nlohmann::json()},
                     {"actual", std::isfinite(check.actual) ? nlohmann::json(check.actual) : nlohmann::json()}};
  return json;
}

namespace {

OracleCheck check_from_json(const nlohmann::json& json) {
  OracleCheck check;
  check.bound = json.at("bound").get<double>();
  check.error = json.at("error").is_null() ? std::numeric_limits<double>::infinity() : json["error"].get<double>();
  if (json.contains("worst")) {
    const nlohmann::json& worst = json["worst"];
    check.x = worst.at("x").get<int>();
    check.y = worst.at("y").get<int>();
    check.channel = static_cast<int>(std::string("RGBA").find(worst.at("channel").get<std::string>()));
    check.expected = worst["expected"].is_null() ? std::nan("") : worst["expected"].get<double>();
    check.actual = worst["actual"].is_null() ? std::nan("") : worst["actual"].get<double>();
  }
  return check;
}

// The three numbers of a case as JUnit properties (compiler_error, executor_error in format units, their bounds,
// precision_max_abs); none when the case was not rendered.
std::string oracle_properties(const CaseResult& result) {
  if (!result.evaluation) return "";
  std::string text = "<properties>";
  auto property = [&](const char* name, double value) {
    char number[64];
    std::snprintf(number, sizeof number, "%.6g", value);
    text += std::string("<property name=\"") + name + "\" value=\"" + number + "\"/>";
  };
  if (const auto& check = result.evaluation->compiler) {
    property("compiler_error", check->error);
    property("compiler_bound", check->bound);
  }
  if (const auto& check = result.evaluation->executor) {
    property("executor_error", check->error);
    property("executor_bound", check->bound);
  }
  property("precision_max_abs", result.evaluation->metrics.at(testfile::Metric::max_abs));
  return text + "</properties>";
}

// The oracles that disagreed, as the verdicts name them ("compiler, precision"); "" when none did.
std::string disagreeing_names(const CaseResult& result) {
  std::string names;
  if (!result.evaluation) return names;
  for (Oracle oracle : result.evaluation->disagreeing)
    names += (names.empty() ? "" : ", ") + std::string(oracle_name(oracle));
  return names;
}

}  // namespace

std::string category_of(const std::string& test_id) { return test_id.substr(0, test_id.find('/')); }

nlohmann::json case_json(const CaseResult& result) {
  nlohmann::json json = {{"test", result.test_id},
                         {"precision", std::string(precision_name(result.precision))},
                         {"target", result.target},
                         {"status", std::string(case_status_name(result.status))},
                         {"outcome", std::string(case_outcome_name(result.outcome))},
                         {"message", result.message},
                         {"passes", result.pass_count},
                         {"pixels_filled", result.pixels_filled},
                         {"reference_ms", result.reference_milliseconds},
                         {"render_ms", result.render_milliseconds},
                         {"gpu_ms", result.gpu_milliseconds},
                         {"metrics_ms", result.metrics_milliseconds},
                         {"simulator_ms", result.simulator_milliseconds},
                         {"reproduce", result.reproduce}};
  json["lut_size"] = result.lut_size;
  json["cost_model"] = std::string(select::cost_model_name(result.cost_model));
  json["texture_bytes"] = result.texture_bytes;
  json["framebuffer_bytes"] = result.framebuffer_bytes;
  if (!result.folded_into.empty()) json["folded_into"] = result.folded_into;
  if (result.warm)
    json["warm"] = {{"frames", result.warm->frames},
                    {"wall_median_ms", result.warm->wall_median},
                    {"wall_min_ms", result.warm->wall_min},
                    {"wall_max_ms", result.warm->wall_max},
                    {"gpu_median_ms", result.warm->gpu_median}};
  // JSON has no infinity: identical images (PSNR +inf) are written as null.
  if (result.extra)
    json["extra_metrics"] = {{"flip_max", result.extra->flip_max},
                             {"psnr", std::isfinite(result.extra->psnr) ? nlohmann::json(result.extra->psnr) : nullptr},
                             {"ulp_max", result.extra->ulp_max},
                             {"ulp_mean", result.extra->ulp_mean}};
  if (result.first_status) json["first_status"] = std::string(case_status_name(*result.first_status));
  if (result.divergence) json["divergence"] = *result.divergence;
  if (!result.artifacts.empty()) json["artifacts"] = result.artifacts;
  if (result.evaluation) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [metric, value] : result.evaluation->metrics)
      metrics[std::string(testfile::metric_name(metric))] = value;
    json["metrics"] = metrics;
    const metrics::NonFiniteCensus& census = result.evaluation->census;
    json["non_finite"] = {{"reference_nan", census.reference_nan},
                          {"reference_inf", census.reference_inf},
                          {"result_nan", census.test_nan},
                          {"result_inf", census.test_inf},
                          {"failures", census.failures}};
    // The three oracles: (a) compiler error, (b) executor error, (c) precision loss (the metrics above).
    nlohmann::json oracles = {{"precision",
                               {{"holds", result.evaluation->precision_holds},
                                {"max_abs", result.evaluation->metrics.at(testfile::Metric::max_abs)},
                                {"flip_mean", result.evaluation->metrics.at(testfile::Metric::flip_mean)}}}};
    if (result.evaluation->compiler) oracles["compiler"] = oracle_check_json(*result.evaluation->compiler);
    if (result.evaluation->executor) oracles["executor"] = oracle_check_json(*result.evaluation->executor);
    json["oracles"] = oracles;
    nlohmann::json disagreeing = nlohmann::json::array();
    for (Oracle oracle : result.evaluation->disagreeing) disagreeing.push_back(std::string(oracle_name(oracle)));
    json["disagreeing"] = disagreeing;
  }
  return json;
}

CaseResult case_from_json(const nlohmann::json& json) {
  CaseResult result;
  result.test_id = json.at("test").get<std::string>();
  result.precision = parse_precision(json.at("precision").get<std::string>()).value_or(Precision::fp32);
  const std::string status = json.at("status").get<std::string>();
  result.status = parse_case_status(status).value_or(CaseStatus::error);
  if (!parse_case_status(status)) throw std::invalid_argument("field 'status': '" + status + "' is not a case status");
  if (json.contains("target")) result.target = json["target"].get<std::string>();
  if (json.contains("outcome")) {
    const std::string outcome = json["outcome"].get<std::string>();
    if (!parse_case_outcome(outcome))
      throw std::invalid_argument("field 'outcome': '" + outcome + "' is not a case outcome");
    result.outcome = *parse_case_outcome(outcome);
  }
  if (json.contains("lut_size")) result.lut_size = json["lut_size"].get<int>();
  if (json.contains("cost_model")) {
    const std::string model = json["cost_model"].get<std::string>();
    if (!select::parse_cost_model(model))
      throw std::invalid_argument("field 'cost_model': '" + model + "' is not a cost model");
    result.cost_model = *select::parse_cost_model(model);
  }
  if (json.contains("texture_bytes")) result.texture_bytes = json["texture_bytes"].get<long long>();
  if (json.contains("framebuffer_bytes")) result.framebuffer_bytes = json["framebuffer_bytes"].get<long long>();
  if (json.contains("folded_into")) result.folded_into = json["folded_into"].get<std::string>();
  if (json.contains("warm")) {
    const nlohmann::json& warm = json["warm"];
    result.warm = WarmTiming{warm.at("frames").get<int>(), warm.at("wall_median_ms").get<double>(),
                             warm.at("wall_min_ms").get<double>(), warm.at("wall_max_ms").get<double>(),
                             warm.at("gpu_median_ms").get<double>()};
  }
  if (json.contains("extra_metrics")) {
    const nlohmann::json& extra = json["extra_metrics"];
    result.extra = ExtraMetrics{
        extra.at("flip_max").get<double>(),
        extra.at("psnr").is_null() ? std::numeric_limits<double>::infinity() : extra.at("psnr").get<double>(),
        extra.at("ulp_max").get<double>(), extra.at("ulp_mean").get<double>()};
  }
  if (json.contains("first_status")) result.first_status = parse_case_status(json["first_status"].get<std::string>());
  result.message = json.at("message").get<std::string>();
  result.pass_count = json.at("passes").get<int>();
  result.pixels_filled = json.at("pixels_filled").get<long long>();
  result.reference_milliseconds = json.at("reference_ms").get<double>();
  result.render_milliseconds = json.at("render_ms").get<double>();
  result.gpu_milliseconds = json.at("gpu_ms").get<double>();
  result.metrics_milliseconds = json.at("metrics_ms").get<double>();
  result.simulator_milliseconds = json.value("simulator_ms", 0.0);
  result.reproduce = json.at("reproduce").get<std::string>();
  if (json.contains("divergence")) result.divergence = json["divergence"].get<std::string>();
  if (json.contains("artifacts")) result.artifacts = json["artifacts"].get<std::vector<std::string>>();
  if (json.contains("metrics")) {
    CaseEvaluation evaluation;
    evaluation.status = result.status;
    for (testfile::Metric metric : testfile::all_metrics) {
      std::string name(testfile::metric_name(metric));
      if (json["metrics"].contains(name)) evaluation.metrics[metric] = json["metrics"][name].get<double>();
    }
    if (json.contains("non_finite")) {
      const nlohmann::json& census = json["non_finite"];
      evaluation.census.reference_nan = census.at("reference_nan").get<decltype(evaluation.census.reference_nan)>();
      evaluation.census.reference_inf = census.at("reference_inf").get<decltype(evaluation.census.reference_inf)>();
      evaluation.census.test_nan = census.at("result_nan").get<decltype(evaluation.census.test_nan)>();
      evaluation.census.test_inf = census.at("result_inf").get<decltype(evaluation.census.test_inf)>();
      evaluation.census.failures = census.at("failures").get<decltype(evaluation.census.failures)>();
    }
    if (json.contains("oracles")) {
      const nlohmann::json& oracles = json["oracles"];
      if (oracles.contains("compiler")) evaluation.compiler = check_from_json(oracles["compiler"]);
      if (oracles.contains("executor")) evaluation.executor = check_from_json(oracles["executor"]);
      evaluation.precision_holds = oracles.at("precision").at("holds").get<bool>();
    }
    if (json.contains("disagreeing"))
      for (const nlohmann::json& name : json["disagreeing"])
        for (Oracle oracle : {Oracle::compiler, Oracle::executor, Oracle::precision})
          if (oracle_name(oracle) == name.get<std::string>()) evaluation.disagreeing.push_back(oracle);
    result.evaluation = std::move(evaluation);
  }
  return result;
}

std::string summary_table(const std::vector<CaseResult>& results) {
  struct Row {
    std::array<int, std::size(all_case_statuses)> counts{};  // by CaseStatus
    double worst_flip = 0, worst_max_abs = 0;
    std::string worst_flip_case;
    // (a) and (b) over every case, divergences included: the worst error as a fraction of its bound.
    double worst_compiler = 0, worst_executor = 0;
  };
  std::map<std::pair<std::string, int>, Row> rows;  // (category, precision)
  std::array<int, 6> outcomes{};                    // by CaseOutcome
  for (const CaseResult& result : results) {
    ++outcomes[static_cast<std::size_t>(result.outcome)];
    for (const std::string& category : {category_of(result.test_id), std::string("(all)")}) {
      Row& row = rows[{category, static_cast<int>(result.precision)}];
      ++row.counts[static_cast<std::size_t>(result.status)];
      if (!result.evaluation) continue;
      auto fraction = [](const std::optional<OracleCheck>& check) {
        if (!check) return 0.0;
        return check->bound > 0 ? check->error / check->bound : check->error;
      };
      row.worst_compiler = std::max(row.worst_compiler, fraction(result.evaluation->compiler));
      row.worst_executor = std::max(row.worst_executor, fraction(result.evaluation->executor));
      double flip = result.evaluation->metrics.at(testfile::Metric::flip_mean);
      double max_abs = result.evaluation->metrics.at(testfile::Metric::max_abs);
      // Declared divergences are allowed to be far off; the worst figures are those of passing cases.
      if (result.status != CaseStatus::pass) continue;
      if (flip > row.worst_flip) row.worst_flip = flip, row.worst_flip_case = result.test_id;
      row.worst_max_abs = std::max(row.worst_max_abs, max_abs);
    }
  }
  // The category column is as wide as the longest name, so that the columns stay aligned.
  int width = 12;
  for (const auto& [key, row] : rows) width = std::max(width, static_cast<int>(key.first.size()));
  std::string text;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s %-6s %6s %9s %6s %6s %6s %7s %6s %9s %9s %11s %11s  %s\n", width, "category",
                "prec", "pass", "exp-div", "fail", "error", "crash", "timeout", "other", "(a)/bound", "(b)/bound",
                "worst FLIP", "worst |Δ|", "worst FLIP case (passing cases)");
  text += line;
  auto add = [&](const std::pair<std::string, int>& key, const Row& row) {
    auto count = [&](CaseStatus status) { return row.counts[static_cast<std::size_t>(status)]; };
    std::snprintf(line, sizeof line, "%-*s %-6s %6d %9d %6d %6d %6d %7d %6d %9.3g %9.3g %11.5f %11.3g  %s\n", width,
                  key.first.c_str(), std::string(precision_name(static_cast<Precision>(key.second))).c_str(),
                  count(CaseStatus::pass), count(CaseStatus::expected_divergence), count(CaseStatus::fail),
                  count(CaseStatus::error), count(CaseStatus::crash), count(CaseStatus::timeout),
                  count(CaseStatus::resource_error) + count(CaseStatus::not_supported), row.worst_compiler,
                  row.worst_executor, row.worst_flip, row.worst_max_abs, row.worst_flip_case.c_str());
    text += line;
  };
  for (const auto& [key, row] : rows)
    if (key.first != "(all)") add(key, row);
  for (const auto& [key, row] : rows)
    if (key.first == "(all)") add(key, row);
  auto outcome = [&](CaseOutcome which) { return outcomes[static_cast<std::size_t>(which)]; };
  std::snprintf(line, sizeof line,
                "%zu cases: %d unexpected (%d failures, %d passes the baseline expected to fail), %d flaky (%d known), "
                "%d expected failures\n",
                results.size(), outcome(CaseOutcome::unexpected_failure) + outcome(CaseOutcome::unexpected_pass),
                outcome(CaseOutcome::unexpected_failure), outcome(CaseOutcome::unexpected_pass),
                outcome(CaseOutcome::flake) + outcome(CaseOutcome::known_flake), outcome(CaseOutcome::known_flake),
                outcome(CaseOutcome::expected_failure));
  text += line;
  return text;
}

std::string junit_xml(const std::vector<CaseResult>& results) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"mpshade conform\">\n";
  for (Precision precision : all_precisions) {
    std::string cases;
    int count = 0, failures = 0, errors = 0, skipped = 0;
    double seconds = 0;
    for (const CaseResult& result : results) {
      if (result.precision != precision) continue;
      ++count;
      double time = (result.reference_milliseconds + result.render_milliseconds + result.simulator_milliseconds +
                     result.metrics_milliseconds) /
                    1e3;
      seconds += time;
      std::string name = result.test_id.substr(result.test_id.find('/') + 1);
      char attributes[64];
      std::snprintf(attributes, sizeof attributes, "%.3f", time);
      cases += "    <testcase classname=\"" + xml_escaped(category_of(result.test_id)) + "\" name=\"" +
               xml_escaped(name) + "\" time=\"" + attributes + "\">" + oracle_properties(result);
      const std::string status(case_status_name(result.status));
      if (result.outcome == CaseOutcome::expected_failure || result.outcome == CaseOutcome::known_flake) {
        ++skipped;
        cases +=
            "<skipped message=\"" + std::string(case_outcome_name(result.outcome)) + " (baseline): " + status + "\"/>";
      } else if (result.outcome == CaseOutcome::unexpected_pass) {
        ++failures;
        cases += "<failure message=\"unexpected pass\">the baseline expects this case to fail; it is " + status +
                 " now: update the baseline</failure>";
      } else if (result.status == CaseStatus::fail) {
        ++failures;
        std::string oracles = disagreeing_names(result);
        cases += "<failure message=\"" +
                 xml_escaped(oracles.empty() ? "bound violated" : oracles + " oracle disagreed") + "\">" +
                 xml_escaped(result.message + "reproduce: " + result.reproduce) + "</failure>";
      } else if (result.status == CaseStatus::not_supported) {
        ++skipped;
        cases += "<skipped message=\"not supported\">" + xml_escaped(result.message) + "</skipped>";
      } else if (!case_status_is_good(result.status)) {
        ++errors;
        cases += "<error message=\"" + status + "\">" + xml_escaped(result.message) + "</error>";
      } else if (result.status == CaseStatus::expected_divergence) {
        cases += "<system-out>expected divergence: " + xml_escaped(result.divergence.value_or("")) + "</system-out>";
      }
      if (result.outcome == CaseOutcome::flake)
        cases += "<system-out>flake: " + std::string(case_status_name(result.first_status.value_or(CaseStatus::fail))) +
                 " at the first run, " + status + " when rerun</system-out>";
      cases += "</testcase>\n";
    }
    if (count == 0) continue;
    char header[256];
    std::snprintf(header, sizeof header,
                  "  <testsuite name=\"conformance.%s\" tests=\"%d\" failures=\"%d\" errors=\"%d\" skipped=\"%d\" "
                  "time=\"%.3f\">\n",
                  std::string(precision_name(precision)).c_str(), count, failures, errors, skipped, seconds);
    xml += header + cases + "  </testsuite>\n";
  }
  return xml + "</testsuites>\n";
}

}  // namespace mpshade::conformance
