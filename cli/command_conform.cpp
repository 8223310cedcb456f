// mpshade conform: run a corpus of shader tests at the chosen precisions against the reference and report
// (summary table on stdout; optionally JUnit XML and JSON with every metric, passes, pixels and times).
//
// With -j N the cases run in N worker processes (fork before any GL context exists: one OSMesa context per
// process), each handed whole tests so that a test's reference is rendered once for its precisions. Workers
// hand their results back as JSON lines in temporary files that the parent merges in corpus order.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/case_runner.h"
#include "conformance/runner/corpus_index.h"

namespace mpshade::cli {

namespace {

struct ConformOptions {
  std::string corpus = "corpus";
  std::vector<std::string> precisions;
  std::string filter;
  bool quick = false;
  std::string junit;
  std::string json;
  std::string artifacts;
  int jobs = 1;
};

struct PlannedTest {
  conformance::CorpusEntry entry;
  std::vector<Precision> precisions;  // the cases of this test that the filter keeps
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade conform: error: %s\n", message.c_str());
  return exit_failure;
}

// Writes `text` to `path` atomically (temporary name, then rename).
bool write_file(const std::string& path, const std::string& text) {
  std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out) return false;
  }
  std::error_code failure;
  std::filesystem::rename(temporary, path, failure);
  return !failure;
}

// Runs `tests` (every `stride`-th from `first`) in this process, one result per line of JSON into `out`.
void run_tests(const std::vector<PlannedTest>& tests, std::size_t first, std::size_t stride,
               const std::string& artifacts, std::ostream& out, std::vector<conformance::CaseResult>* kept) {
  conformance::CaseRunner runner(artifacts);
  for (std::size_t i = first; i < tests.size(); i += stride) {
    const PlannedTest& planned = tests[i];
    auto read = testfile::read_test_file(planned.entry.path);
    for (Precision precision : planned.precisions) {
      conformance::CaseResult result;
      if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) {
        result.test_id = planned.entry.id;
        result.precision = precision;
        result.message = failure->render();
      } else {
        result = runner.run(std::get<testfile::TestFile>(read), planned.entry.id, precision);
      }
      if (result.status == conformance::CaseStatus::fail || result.status == conformance::CaseStatus::error) {
        std::string line = std::string(conformance::case_status_name(result.status)) + ": " + result.test_id + " at " +
                           std::string(precision_name(precision)) + "\n" + result.message +
                           "  reproduce: " + result.reproduce + "\n";
        std::fputs(line.c_str(), stderr);
      }
      out << conformance::case_json(result).dump() << "\n";
      if (kept) kept->push_back(std::move(result));
    }
  }
}

int run_conform(const ConformOptions& options) {
  std::vector<Precision> precisions;
  for (const std::string& name : options.precisions) precisions.push_back(*parse_precision(name));
  if (precisions.empty()) precisions.assign(all_precisions.begin(), all_precisions.end());
  std::optional<std::regex> filter;
  if (!options.filter.empty()) {
    try {
      filter.emplace(options.filter, std::regex::ECMAScript);
    } catch (const std::regex_error& failure) {
      return error("--filter '" + options.filter + "': not a regular expression (" + failure.what() + ")");
    }
  }

  conformance::CorpusListing listing = conformance::list_corpus(options.corpus);
  for (const std::string& problem : listing.errors) std::fprintf(stderr, "%s\n", problem.c_str());
  if (!listing.errors.empty()) return exit_failure;

  std::vector<PlannedTest> tests;
  std::size_t case_count = 0;
  for (const conformance::CorpusEntry& entry : listing.entries) {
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
  if (tests.empty()) return error("no test of '" + options.corpus + "' matches (see --filter, --precision, --quick)");

  std::vector<conformance::CaseResult> results;
  std::size_t jobs = static_cast<std::size_t>(std::max(1, options.jobs));
  if (jobs == 1) {
    std::ostringstream ignored;
    run_tests(tests, 0, 1, options.artifacts, ignored, &results);
  } else {
    std::filesystem::path scratch =
        std::filesystem::temp_directory_path() / ("mpshade-conform-" + std::to_string(::getpid()));
    std::filesystem::create_directories(scratch);
    std::vector<pid_t> workers;
    for (std::size_t worker = 0; worker < jobs; ++worker) {
      std::fflush(nullptr);
      pid_t pid = ::fork();
      if (pid < 0) return error("cannot start worker processes (fork failed)");
      if (pid == 0) {
        int status = exit_success;
        try {
          std::ofstream out(scratch / (std::to_string(worker) + ".jsonl"));
          run_tests(tests, worker, jobs, options.artifacts, out, nullptr);
          if (!out) status = exit_failure;
        } catch (const std::exception& failure) {
          std::fprintf(stderr, "mpshade conform: worker %zu: %s\n", worker, failure.what());
          status = exit_internal_error;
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
    std::vector<std::vector<conformance::CaseResult>> by_worker(jobs);
    for (std::size_t worker = 0; worker < jobs; ++worker) {
      std::ifstream in(scratch / (std::to_string(worker) + ".jsonl"));
      std::string line;
      while (std::getline(in, line))
        by_worker[worker].push_back(conformance::case_from_json(nlohmann::json::parse(line)));
    }
    std::error_code ignored;
    std::filesystem::remove_all(scratch, ignored);
    std::vector<std::size_t> next(jobs, 0);
    for (std::size_t i = 0; i < tests.size(); ++i) {
      std::vector<conformance::CaseResult>& mine = by_worker[i % jobs];
      for (std::size_t k = 0; k < tests[i].precisions.size() && next[i % jobs] < mine.size(); ++k)
        results.push_back(std::move(mine[next[i % jobs]++]));
    }
    if (!workers_ok || results.size() != case_count)
      return error("a worker process failed: " + std::to_string(results.size()) + " of " + std::to_string(case_count) +
                   " cases reported");
  }

  std::fputs(conformance::summary_table(results).c_str(), stdout);
  if (!options.junit.empty() && !write_file(options.junit, conformance::junit_xml(results)))
    return error("--junit '" + options.junit + "': cannot write");
  if (!options.json.empty()) {
    nlohmann::json cases = nlohmann::json::array();
    for (const conformance::CaseResult& result : results) cases.push_back(conformance::case_json(result));
    nlohmann::json document = {{"corpus", options.corpus}, {"cases", cases}};
    if (!write_file(options.json, document.dump(1) + "\n")) return error("--json '" + options.json + "': cannot write");
  }
  for (const conformance::CaseResult& result : results)
    if (result.status == conformance::CaseStatus::fail || result.status == conformance::CaseStatus::error)
      return exit_failure;
  return exit_success;
}

}  // namespace

Command add_conform_command(CLI::App& parent) {
  auto options = std::make_shared<ConformOptions>();
  CLI::App* app = parent.add_subcommand("conform", "Run the conformance corpus against the reference");
  app->footer(
      "Runs every test file (*.shader_test) below --corpus at each --precision: the multipass image against the\n"
      "fp64 reference, judged by the test's [expect] bounds (corpus/README.md). Prints failures as they happen\n"
      "and a summary per category and precision. Exit status: 0 every case passed or is a declared divergence,\n"
      "1 a case failed or could not be rendered, 2 usage errors.");
  app->add_option("--corpus", options->corpus, "Corpus folder")->capture_default_str()->type_name("DIR");
  app->add_option("--precision", options->precisions, "rgba8, fp16 or fp32 (repeatable; default all three)")
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}));
  app->add_option("--filter", options->filter, "Only cases whose name ID/PRECISION matches this regular expression")
      ->type_name("REGEX");
  app->add_flag("--quick", options->quick, "Only the tests marked 'quick: yes' (the conformance.quick label)");
  app->add_option("--junit", options->junit, "Write JUnit XML")->type_name("OUT.xml");
  app->add_option("--json", options->json, "Write every case's metrics, passes, pixels and times as JSON")
      ->type_name("OUT.json");
  app->add_option("--artifacts", options->artifacts, "Write reference, result and FLIP heatmap of failures into DIR")
      ->type_name("DIR");
  app->add_option("-j", options->jobs, "Worker processes")->check(CLI::Range(1, 64))->capture_default_str();
  return Command{app, [options] { return run_conform(*options); }};
}

}  // namespace mpshade::cli
