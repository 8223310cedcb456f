// What a conformance run reports: each case as JSON (every metric, passes, pixels filled, times), the run as
// JUnit XML, and the summary table per category and precision (pass / expected divergence / fail / error,
// worst FLIP and max abs) that `mpshade conform` and ./ci/main print.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "conformance/runner/case_runner.h"

namespace mpshade::conformance {

nlohmann::json case_json(const CaseResult& result);
// One oracle's check: error (null for a NaN/Inf class mismatch, with "class_mismatch"), bound, holds, the worst
// pixel with both values (null when not finite).
nlohmann::json oracle_check_json(const OracleCheck& check);
// The inverse of case_json for what the summary and JUnit need (worker processes hand results over as JSON).
CaseResult case_from_json(const nlohmann::json& json);

// A whole run as `mpshade conform --json` writes it: {"corpus", "target", "shard" (when sharded), "cases"}.
struct RunDocument {
  std::string corpus;
  std::string target = "gl12";
  std::string shard;  // "I/N", or empty for a whole run
  std::vector<CaseResult> cases;
};
nlohmann::json run_json(const RunDocument& run);
// Reads a run document; on failure a message naming the file and the field ("cases[12].status: ...").
std::variant<RunDocument, std::string> read_run_document(const std::string& path);
// Joins the cases of shard runs into one run in corpus order (test id, then precision); a case found in two
// documents is an error naming both files.
std::variant<std::vector<CaseResult>, std::string> merge_runs(const std::vector<std::string>& paths,
                                                              const std::vector<RunDocument>& runs);

// A test's category: the first folder of its id ("language/add_beyond_one" → "language").
std::string category_of(const std::string& test_id);

// The summary table, one row per category × precision and a total row per precision.
std::string summary_table(const std::vector<CaseResult>& results);

// JUnit XML: one <testsuite> per precision, one <testcase> per case (classname = category); failures and
// errors carry the message; expected divergences say so in <system-out>.
std::string junit_xml(const std::vector<CaseResult>& results);

}  // namespace mpshade::conformance
