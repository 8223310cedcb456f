// mpshade conform: run a corpus of shader tests at the chosen precisions against the reference and report
// (summary table on stdout; optionally JUnit XML and JSON with every metric, passes, pixels and times). Cases
// run in supervised worker processes (a crash or hang is that case's verdict), are judged against a
// baseline with flakes told apart by a rerun, can be split into shards and merged, and can be compared with
// an earlier run (conformance/runner/).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/corpus_options.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_run.h"
#include "conformance/runner/run_comparison.h"
#include "core/support/internal_error.h"
#include "core/support/output_file.h"

namespace mpshade::cli {

namespace {

struct ConformOptions {
  CorpusOptions corpus;
  std::string junit;
  std::string json;
  std::string artifacts;
  std::string baseline;
  bool no_rerun = false;
  std::vector<std::string> merge;
  std::string compare;
  std::string compare_json;
  double drift = 0.5;
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade conform: error: %s\n", message.c_str());
  return exit_failure;
}

std::string case_line(const conformance::CaseResult& result) {
  return std::string(case_status_name(result.status)) + ": " + result.test_id + " at " +
         std::string(precision_name(result.precision));
}

std::string case_report(const conformance::CaseResult& result) {
  std::string text = case_line(result) + "\n" + result.message;
  if (!text.empty() && text.back() != '\n') text += '\n';
  if (!result.reproduce.empty()) text += "  reproduce: " + result.reproduce + "\n";
  return text;
}

// The run's cases: run now, or merged from shard files.
std::variant<conformance::RunDocument, std::string> obtain_run(const ConformOptions& options) {
  conformance::RunDocument run;
  run.corpus = options.corpus.corpus;
  run.target = options.corpus.target;
  if (!options.merge.empty()) {
    std::vector<conformance::RunDocument> shards;
    for (const std::string& path : options.merge) {
      auto read = conformance::read_run_document(path);
      if (const auto* problem = std::get_if<std::string>(&read)) return "--merge " + *problem;
      shards.push_back(std::move(std::get<conformance::RunDocument>(read)));
    }
    auto merged = conformance::merge_runs(options.merge, shards);
    if (const auto* problem = std::get_if<std::string>(&merged)) return "--merge: " + *problem;
    run.cases = std::move(std::get<std::vector<conformance::CaseResult>>(merged));
    run.corpus = shards.front().corpus;
    run.target = shards.front().target;
    return run;
  }

  conformance::CorpusRunOptions settings;
  if (auto problem = corpus_run_options(options.corpus, settings)) return *problem;
  settings.artifacts = options.artifacts;
  settings.rerun_failures = !options.no_rerun;
  if (!options.baseline.empty()) {
    auto baseline = conformance::read_baseline(options.baseline);
    if (const auto* problem = std::get_if<std::string>(&baseline)) return "--baseline:\n" + *problem;
    settings.baseline = std::move(std::get<conformance::Baseline>(baseline));
  }
  for (const conformance::Shard& shard : settings.shards)
    run.shard += (run.shard.empty() ? "" : ", then ") + std::to_string(shard.index) + "/" + std::to_string(shard.count);

  ProgressLine progress;
  std::size_t unexpected = 0;
  settings.on_result = [&](const conformance::CaseResult& result, std::size_t done, std::size_t total, bool rerun) {
    if (!rerun && conformance::case_outcome_is_unexpected(result.outcome)) {
      ++unexpected;
      progress.print_above(case_report(result));
    } else if (rerun) {
      progress.print_above("rerun of " + result.test_id + " at " + std::string(precision_name(result.precision)) +
                           ": " + std::string(case_status_name(result.status)) +
                           (conformance::case_status_is_good(result.status) ? " (a flake)" : " again"));
    }
    progress.update(done, total, unexpected, rerun);
  };
  auto outcome = conformance::run_corpus(settings);
  progress.finish();
  if (const auto* problem = std::get_if<std::string>(&outcome)) return *problem;
  run.cases = std::move(std::get<std::vector<conformance::CaseResult>>(outcome));
  return run;
}

int run_conform(const ConformOptions& options) {
  std::vector<std::filesystem::path> inputs(options.merge.begin(), options.merge.end());
  if (!options.compare.empty()) inputs.push_back(options.compare);
  if (!options.baseline.empty()) inputs.push_back(options.baseline);
  if (std::optional<std::string> problem = check_outputs(
          {{"--junit", options.junit}, {"--json", options.json}, {"--compare-json", options.compare_json}}, inputs))
    return error(*problem);
  std::optional<conformance::RunDocument> earlier;
  if (!options.compare.empty()) {  // read first: a bad file is reported before the run, not after it
    auto read = conformance::read_run_document(options.compare);
    if (const auto* problem = std::get_if<std::string>(&read)) return error("--compare " + *problem);
    earlier = std::move(std::get<conformance::RunDocument>(read));
  }
  auto obtained = obtain_run(options);
  if (const auto* problem = std::get_if<std::string>(&obtained)) return error(*problem);
  const conformance::RunDocument& run = std::get<conformance::RunDocument>(obtained);
  const std::vector<conformance::CaseResult>& results = run.cases;

  // Off a terminal nothing was printed while running: the unexpected results and flakes come here, in
  // corpus order, before the summary.
  std::string findings;
  for (const conformance::CaseResult& result : results) {
    if (conformance::case_outcome_is_unexpected(result.outcome)) {
      findings += (result.outcome == conformance::CaseOutcome::unexpected_pass
                       ? "unexpected pass (the baseline expects a failure): " + case_line(result) + "\n"
                       : case_report(result));
    } else if (result.outcome == conformance::CaseOutcome::flake) {
      findings += "flake: " + result.test_id + " at " + std::string(precision_name(result.precision)) + " was " +
                  std::string(case_status_name(result.first_status.value_or(conformance::CaseStatus::fail))) +
                  ", then " + std::string(case_status_name(result.status)) + " when rerun\n";
    }
  }
  std::fputs(findings.c_str(), stderr);
  std::fputs(conformance::summary_table(results).c_str(), stdout);
  // Compared once, for the table and for --compare-json (which requires --compare).
  std::optional<conformance::RunComparison> comparison;
  if (earlier) {
    comparison = conformance::compare_runs(earlier->cases, results, options.drift);
    std::fputs(("\n" + conformance::comparison_table(*comparison, options.compare, "this run")).c_str(), stdout);
  }
  std::optional<std::string> unwritten = write_outputs(
      {{{"--compare-json", options.compare_json},
        [&](const std::filesystem::path& path) {
          MPSHADE_ASSERT(comparison.has_value(), "--compare-json without --compare (CLI11 requires it)");
          write_file_atomically(path,
                                conformance::comparison_json(*comparison, options.compare, "this run").dump(1) + "\n");
        }},
       {{"--junit", options.junit},
        [&](const std::filesystem::path& path) { write_file_atomically(path, conformance::junit_xml(results)); }},
       {{"--json", options.json}, [&](const std::filesystem::path& path) {
          write_file_atomically(path, conformance::run_json(run).dump(1) + "\n");
        }}});
  if (unwritten) return error(*unwritten);
  for (const conformance::CaseResult& result : results)
    if (conformance::case_outcome_is_unexpected(result.outcome)) return exit_failure;
  return exit_success;
}

}  // namespace

Command add_conform_command(CLI::App& parent) {
  auto options = std::make_shared<ConformOptions>();
  CLI::App* app = parent.add_subcommand("conform", "Run the conformance corpus against the reference");
  app->footer(
      "Runs every test file (*.shader_test) below --corpus at each --precision: the multipass image against the\n"
      "fp64 reference, judged by the test's [expect] bounds (corpus/README.md). Cases run in -j worker\n"
      "processes; a case that crashes, exceeds --timeout or --memory-limit is its own verdict (crash, timeout,\n"
      "resource-error) and the run goes on. A failure the --baseline does not list is rerun once: passing then\n"
      "makes it a flake. On a terminal one line shows the progress; the summary per category and precision is\n"
      "printed at the end, with the unexpected results and flakes before it on stderr.\n"
      "Shards: --shard I/N runs a stable part of the tests (or GTEST_TOTAL_SHARDS/GTEST_SHARD_INDEX); --merge\n"
      "joins the --json files of the shards. --compare OLD.json adds fixes, regressions, new and removed cases\n"
      "and metric drift against an earlier run.\n"
      "Exit status: 0 no unexpected result, 1 an unexpected result (a failure not in the baseline, or a pass the\n"
      "baseline expects to fail) or unreadable inputs, 2 usage errors.");
  add_corpus_options(*app, options->corpus);
  app->add_option("--junit", options->junit, "Write JUnit XML (one testcase per case)")->type_name("OUT.xml");
  app->add_option("--json", options->json, "Write every case's metrics, passes, pixels and times as JSON")
      ->type_name("OUT.json");
  app->add_option("--artifacts", options->artifacts, "Write reference, result and FLIP heatmap of failures into DIR")
      ->type_name("DIR");
  app->add_option("--baseline", options->baseline,
                  "Expected failures and known flakes, a rule a line: EXPECTATION TARGET/PRECISION CASE-REGEX")
      ->type_name("FILE");
  app->add_flag("--no-rerun", options->no_rerun, "Do not rerun unexpected failures (no flake detection)");
  app->add_option("--merge", options->merge, "Join these shard results (--json files) instead of running")
      ->type_name("RUN.json ...")
      ->excludes("--shard");
  app->add_option("--compare", options->compare, "Compare with an earlier run (its --json file)")
      ->type_name("OLD.json");
  app->add_option("--compare-json", options->compare_json, "Write the comparison as JSON")
      ->type_name("OUT.json")
      ->needs("--compare");
  app->add_option("--drift", options->drift,
                  "Relative change of a metric that --compare reports as drift when the verdict stays")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  return Command{app, [options] { return run_conform(*options); }};
}

}  // namespace mpshade::cli
