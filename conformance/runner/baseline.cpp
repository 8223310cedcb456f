// Reading and matching conformance baselines (see baseline.h).
#include "conformance/runner/baseline.h"

#include <fstream>
#include <sstream>

namespace mpshade::conformance {

namespace {

struct Field {
  std::string text;
  int column = 0;  // 1-based
};

std::vector<Field> split_fields(const std::string& line) {
  std::vector<Field> fields;
  std::size_t at = 0;
  while (at < line.size()) {
    if (line[at] == ' ' || line[at] == '\t') {
      ++at;
      continue;
    }
    std::size_t end = line.find_first_of(" \t", at);
    if (end == std::string::npos) end = line.size();
    fields.push_back({line.substr(at, end - at), static_cast<int>(at) + 1});
    at = end;
  }
  return fields;
}

}  // namespace

const BaselineRule* Baseline::rule_for(const std::string& target, Precision precision,
                                       const std::string& test_id) const {
  const std::string precision_text(precision_name(precision));
  for (const BaselineRule& rule : rules) {
    if (rule.target != "*" && rule.target != target) continue;
    if (rule.precision != "*" && rule.precision != precision_text) continue;
    if (std::regex_match(test_id, rule.regex)) return &rule;
  }
  return nullptr;
}

std::variant<Baseline, std::string> parse_baseline(const std::string& path, const std::string& text) {
  Baseline baseline;
  baseline.path = path;
  std::string errors;
  auto error = [&](int line, int column, const std::string& message) {
    errors += path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + message + "\n";
  };
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (std::size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::vector<Field> fields = split_fields(line);
    if (fields.empty()) continue;
    if (fields.size() != 3) {
      error(number, fields.front().column,
            "a rule is three fields, EXPECTATION TARGET/PRECISION CASE-REGEX (e.g. 'fail gl12/rgba8 "
            "extremes/.*'); this line has " +
                std::to_string(fields.size()));
      continue;
    }
    BaselineRule rule;
    rule.line = number;
    if (fields[0].text == "flake") {
      rule.flake = true;
    } else if (auto status = parse_case_status(fields[0].text);
               status && *status != CaseStatus::pass && *status != CaseStatus::expected_divergence) {
      rule.expected = *status;
    } else {
      error(number, fields[0].column,
            "'" + fields[0].text +
                "' is not an expectation: use flake, fail, error, crash, timeout, resource-error or not-supported");
      continue;
    }
    std::size_t slash = fields[1].text.find('/');
    if (slash == std::string::npos) {
      error(number, fields[1].column, "'" + fields[1].text + "': write TARGET/PRECISION, e.g. gl12/fp16 or */*");
      continue;
    }
    rule.target = fields[1].text.substr(0, slash);
    rule.precision = fields[1].text.substr(slash + 1);
    if (rule.precision != "*" && !parse_precision(rule.precision)) {
      error(number, fields[1].column + static_cast<int>(slash) + 1,
            "'" + rule.precision + "' is not a precision: rgba8, fp16, fp32 or *");
      continue;
    }
    rule.pattern = fields[2].text;
    try {
      rule.regex = std::regex(rule.pattern, std::regex::ECMAScript);
    } catch (const std::regex_error& failure) {
      error(number, fields[2].column, "'" + rule.pattern + "' is not a regular expression (" + failure.what() + ")");
      continue;
    }
    baseline.rules.push_back(std::move(rule));
  }
  if (!errors.empty()) return errors;
  return baseline;
}

std::variant<Baseline, std::string> read_baseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) return path + ": error: cannot read the baseline file\n";
  std::ostringstream text;
  text << in.rdbuf();
  return parse_baseline(path, text.str());
}

}  // namespace mpshade::conformance
