// Running a corpus in worker processes (see corpus_run.h). Workers hand their results back as JSON lines in
// temporary files that the parent merges in corpus order.
#include "conformance/runner/corpus_run.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>

#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_index.h"

namespace mpshade::conformance {

namespace {

struct PlannedTest {
  CorpusEntry entry;
  std::vector<Precision> precisions;  // the cases of this test that the filter keeps
};

// Runs `tests` (every `stride`-th from `first`) in this process, one result per line of JSON into `out`.
void run_tests(const std::vector<PlannedTest>& tests, std::size_t first, std::size_t stride,
               const CorpusRunOptions& options, std::ostream& out, std::vector<CaseResult>* kept) {
  CaseRunner runner(options.artifacts);
  for (std::size_t i = first; i < tests.size(); i += stride) {
    const PlannedTest& planned = tests[i];
    auto read = testfile::read_test_file(planned.entry.path);
    for (Precision precision : planned.precisions) {
      CaseResult result;
      if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) {
        result.test_id = planned.entry.id;
        result.precision = precision;
        result.message = failure->render();
      } else {
        result = runner.run(std::get<testfile::TestFile>(read), planned.entry.id, precision);
      }
      if (options.report_failures && (result.status == CaseStatus::fail || result.status == CaseStatus::error)) {
        std::string line = std::string(case_status_name(result.status)) + ": " + result.test_id + " at " +
                           std::string(precision_name(precision)) + "\n" + result.message +
                           "  reproduce: " + result.reproduce + "\n";
        std::fputs(line.c_str(), stderr);
      }
      out << case_json(result).dump() << "\n";
      if (kept) kept->push_back(std::move(result));
    }
  }
}

}  // namespace

std::variant<std::vector<CaseResult>, std::string> run_corpus(const CorpusRunOptions& options) {
  std::vector<Precision> precisions = options.precisions;
  if (precisions.empty()) precisions.assign(all_precisions.begin(), all_precisions.end());
  std::optional<std::regex> filter;
  if (!options.filter.empty()) {
    try {
      filter.emplace(options.filter, std::regex::ECMAScript);
    } catch (const std::regex_error& failure) {
      return "--filter '" + options.filter + "': not a regular expression (" + failure.what() + ")";
    }
  }

  CorpusListing listing = list_corpus(options.corpus);
  if (!listing.errors.empty()) {
    std::string problems;
    for (const std::string& problem : listing.errors) problems += (problems.empty() ? "" : "\n") + problem;
    return problems;
  }

  std::vector<PlannedTest> tests;
  std::size_t case_count = 0;
  for (const CorpusEntry& entry : listing.entries) {
    PlannedTest planned{entry, {}};
    if (options.quick) {
      auto read = testfile::read_test_file(entry.path);
      const auto* test = std::get_if<testfile::TestFile>(&read);
      if (test && !test->quick) continue;
    }
    for (Precision precision : precisions) {
      std::string name = entry.id + "/" + std::string(precision_name(precision));
      if (!filter || std::regex_search(name, *filter)) planned.precisions.push_back(precision);
    }
    if (planned.precisions.empty()) continue;
    case_count += planned.precisions.size();
    tests.push_back(std::move(planned));
  }
  if (tests.empty()) return "no test of '" + options.corpus + "' matches (see --filter, --precision, --quick)";

  std::vector<CaseResult> results;
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, options.jobs));
  if (jobs == 1) {
    std::ostringstream ignored;
    run_tests(tests, 0, 1, options, ignored, &results);
    return results;
  }
  std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("mpshade-corpus-run-" + std::to_string(::getpid()));
  std::filesystem::create_directories(scratch);
  std::vector<pid_t> workers;
  for (std::size_t worker = 0; worker < jobs; ++worker) {
    std::fflush(nullptr);
    pid_t pid = ::fork();
    if (pid < 0) return std::string("cannot start worker processes (fork failed)");
    if (pid == 0) {
      int status = 0;
      try {
        std::ofstream out(scratch / (std::to_string(worker) + ".jsonl"));
        run_tests(tests, worker, jobs, options, out, nullptr);
        if (!out) status = 1;
      } catch (const std::exception& failure) {
        std::fprintf(stderr, "worker %zu: %s\n", worker, failure.what());
        status = 3;
      }
      std::fflush(nullptr);
      ::_exit(status);
    }
    workers.push_back(pid);
  }
  bool workers_ok = true;
  for (pid_t pid : workers) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    workers_ok = workers_ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  // Merge in corpus order: worker k ran tests k, k + jobs, …
  std::vector<std::vector<CaseResult>> by_worker(jobs);
  for (std::size_t worker = 0; worker < jobs; ++worker) {
    std::ifstream in(scratch / (std::to_string(worker) + ".jsonl"));
    std::string line;
    while (std::getline(in, line)) by_worker[worker].push_back(case_from_json(nlohmann::json::parse(line)));
  }
  std::error_code ignored;
  std::filesystem::remove_all(scratch, ignored);
  std::vector<std::size_t> next(jobs, 0);
  for (std::size_t i = 0; i < tests.size(); ++i) {
    std::vector<CaseResult>& mine = by_worker[i % jobs];
    for (std::size_t k = 0; k < tests[i].precisions.size() && next[i % jobs] < mine.size(); ++k)
      results.push_back(std::move(mine[next[i % jobs]++]));
  }
  if (!workers_ok || results.size() != case_count)
    return "a worker process failed: " + std::to_string(results.size()) + " of " + std::to_string(case_count) +
           " cases reported";
  return results;
}

}  // namespace mpshade::conformance
