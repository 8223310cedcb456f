// mpshade conform: run a corpus of shader tests at the chosen precisions against the reference and report
// (summary table on stdout; optionally JUnit XML and JSON with every metric, passes, pixels and times). With
// -j N the cases run in N worker processes (conformance/runner/corpus_run.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/case_runner.h"
#include "conformance/runner/corpus_run.h"
#include "core/support/output_file.h"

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

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade conform: error: %s\n", message.c_str());
  return exit_failure;
}

int run_conform(const ConformOptions& options) {
  if (std::optional<std::string> problem = check_outputs({{"--junit", options.junit}, {"--json", options.json}}, {}))
    return error(*problem);
  conformance::CorpusRunOptions run;
  run.corpus = options.corpus;
  for (const std::string& name : options.precisions) run.precisions.push_back(*parse_precision(name));
  run.filter = options.filter;
  run.quick = options.quick;
  run.artifacts = options.artifacts;
  run.jobs = options.jobs;
  auto outcome = conformance::run_corpus(run);
  if (const auto* problem = std::get_if<std::string>(&outcome)) return error(*problem);
  const std::vector<conformance::CaseResult>& results = std::get<std::vector<conformance::CaseResult>>(outcome);

  std::fputs(conformance::summary_table(results).c_str(), stdout);
  std::optional<std::string> unwritten = write_outputs(
      {{{"--junit", options.junit},
        [&](const std::filesystem::path& path) { write_file_atomically(path, conformance::junit_xml(results)); }},
       {{"--json", options.json}, [&](const std::filesystem::path& path) {
          nlohmann::json cases = nlohmann::json::array();
          for (const conformance::CaseResult& result : results) cases.push_back(conformance::case_json(result));
          nlohmann::json document = {{"corpus", options.corpus}, {"cases", cases}};
          write_file_atomically(path, document.dump(1) + "\n");
        }}});
  if (unwritten) return error(*unwritten);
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
