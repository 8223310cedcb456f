// mpshade compare-runs: two conformance runs (the --json files of `mpshade conform`) case by case — fixes,
// regressions, changed failures, new and removed cases, and metric drift (conformance/runner/run_comparison.h).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/run_comparison.h"
#include "core/support/output_file.h"

namespace mpshade::cli {

namespace {

struct CompareRunsOptions {
  std::string before;
  std::string after;
  std::string json;
  double drift = 0.5;
};

int run_compare_runs(const CompareRunsOptions& options) {
  std::vector<conformance::RunDocument> runs;
  for (const std::string& path : {options.before, options.after}) {
    auto read = conformance::read_run_document(path);
    if (const auto* problem = std::get_if<std::string>(&read)) {
      std::fprintf(stderr, "mpshade compare-runs: error: %s\n", problem->c_str());
      return exit_failure;
    }
    runs.push_back(std::move(std::get<conformance::RunDocument>(read)));
  }
  conformance::RunComparison comparison = conformance::compare_runs(runs[0].cases, runs[1].cases, options.drift);
  std::fputs(conformance::comparison_table(comparison, options.before, options.after).c_str(), stdout);
  if (!options.json.empty() &&
      !write_text_file_atomically(
          options.json, conformance::comparison_json(comparison, options.before, options.after).dump(1) + "\n")) {
    std::fprintf(stderr, "mpshade compare-runs: error: --json '%s': cannot write\n", options.json.c_str());
    return exit_failure;
  }
  return comparison.regressions.empty() ? exit_success : exit_failure;
}

}  // namespace

Command add_compare_runs_command(CLI::App& parent) {
  auto options = std::make_shared<CompareRunsOptions>();
  CLI::App* app = parent.add_subcommand("compare-runs", "Compare two conformance runs case by case");
  app->footer(
      "Reads two `mpshade conform --json` files and lists, case by case, the fixes (bad before, good after),\n"
      "regressions (good before, bad after), failures that changed kind, cases new in AFTER or removed from\n"
      "BEFORE, and cases whose verdict stayed but whose metrics moved by more than --drift (relative) or whose\n"
      "pass count changed. A case the run's baseline expected to fail counts as good.\n"
      "Exit status: 0 no regression, 1 a regression or an unreadable file, 2 usage errors.");
  app->add_option("BEFORE", options->before, "The earlier run")->required()->type_name("A.json");
  app->add_option("AFTER", options->after, "The later run")->required()->type_name("B.json");
  app->add_option("--json", options->json, "Write the comparison as JSON")->type_name("OUT.json");
  app->add_option("--drift", options->drift, "Relative change of a metric reported as drift")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  return Command{app, [options] { return run_compare_runs(*options); }};
}

}  // namespace mpshade::cli
