// A conformance baseline (`mpshade conform --baseline FILE`), after Mesa's deqp-runner: the failures a
// driver or target is known to have and the cases known to be flaky, so that a run fails only on what is
// new. One rule a line:
//
//     # comment
//     EXPECTATION  TARGET/PRECISION  CASE-REGEX
//     fail         gl12/rgba8        extremes/fp16_overflow_.*
//     flake        gl12/*            generated/0042
//
// EXPECTATION is a status (fail, error, crash, timeout, resource-error, not-supported) or `flake`;
// TARGET and PRECISION are names or `*`; CASE-REGEX (ECMAScript) must match the whole test id. The first
// rule that matches a case decides it.
#pragma once

#include <optional>
#include <regex>
#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/case_evaluation.h"

namespace mpshade::conformance {

struct BaselineRule {
  bool flake = false;                      // a known flake: any result is accepted
  CaseStatus expected = CaseStatus::fail;  // else: the status the case is expected to have
  std::string target;                      // "*" for any
  std::string precision;                   // "*" for any
  std::string pattern;
  std::regex regex;
  int line = 0;
};

struct Baseline {
  std::string path;
  std::vector<BaselineRule> rules;
  // The first rule for this case, if any.
  const BaselineRule* rule_for(const std::string& target, Precision precision, const std::string& test_id) const;
};

// Reads a baseline; on failure, the "PATH:LINE:COL: error: ..." lines.
std::variant<Baseline, std::string> read_baseline(const std::string& path);
std::variant<Baseline, std::string> parse_baseline(const std::string& path, const std::string& text);

}  // namespace mpshade::conformance
