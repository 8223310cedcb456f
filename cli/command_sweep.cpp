// mpshade sweep: the precision-sweep report — a corpus run at every precision (or the JSON of an earlier
// `mpshade conform --json`), summarised as what each precision costs and what it loses
// (reports/precision_sweep.h), written as Markdown and JSON.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/corpus_options.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_run.h"
#include "core/support/input_file.h"
#include "core/support/output_file.h"
#include "reports/precision_sweep.h"

namespace mpshade::cli {

namespace {

struct SweepOptions {
  CorpusOptions corpus;
  std::string from;
  std::string output;
  int worst = 10;
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade sweep: error: %s\n", message.c_str());
  return exit_failure;
}

int run_sweep(const SweepOptions& options) {
  std::vector<conformance::CaseResult> results;
  std::string corpus = options.corpus.corpus;
  // The folder is checked before the corpus runs (minutes), not after.
  std::error_code failure;
  if (std::filesystem::exists(options.output, failure) && !std::filesystem::is_directory(options.output, failure))
    return error("-o '" + options.output + "': exists and is not a folder: give a folder for the report");
  if (!options.from.empty()) {
    auto read = conformance::read_run_document(options.from);
    if (const auto* problem = std::get_if<std::string>(&read)) return error("--from " + *problem);
    conformance::RunDocument& run = std::get<conformance::RunDocument>(read);
    results = std::move(run.cases);
    if (!run.corpus.empty()) corpus = run.corpus;
    if (results.empty()) return error("--from '" + options.from + "': holds no cases");
  } else {
    conformance::CorpusRunOptions run;
    if (auto problem = corpus_run_options(options.corpus, run)) return error(*problem);
    ProgressLine progress;  // failures are part of the report, not news: only the count is shown
    std::size_t failed = 0;
    run.on_result = [&](const conformance::CaseResult& result, std::size_t done, std::size_t total, bool rerun) {
      if (!rerun && conformance::case_outcome_is_unexpected(result.outcome)) ++failed;
      progress.update(done, total, failed, rerun);
    };
    run.rerun_failures = false;
    auto outcome = conformance::run_corpus(run);
    progress.finish();
    if (const auto* problem = std::get_if<std::string>(&outcome)) return error(*problem);
    results = std::move(std::get<std::vector<conformance::CaseResult>>(outcome));
  }

  const reports::PrecisionSweep sweep = reports::summarise_sweep(results, options.worst);
  std::filesystem::create_directories(options.output, failure);
  if (!std::filesystem::is_directory(options.output, failure))
    return error("-o '" + options.output + "': cannot create the folder");
  const std::filesystem::path folder(options.output);
  const std::string markdown = reports::sweep_markdown(sweep, corpus);
  if (std::optional<std::string> unwritten =
          write_outputs({{{"-o", folder / "precision_sweep.md"},
                          [&](const std::filesystem::path& path) { write_file_atomically(path, markdown); }},
                         {{"-o", folder / "precision_sweep.json"}, [&](const std::filesystem::path& path) {
                            write_file_atomically(path, reports::sweep_json(sweep, corpus).dump(1) + "\n");
                          }}}))
    return error(*unwritten);
  // The headline table on stdout: everything up to the per-category section.
  std::fputs(markdown.substr(0, markdown.find("\n## Per category")).c_str(), stdout);
  std::printf("\nwrote %s and %s\n", (folder / "precision_sweep.md").c_str(),
              (folder / "precision_sweep.json").c_str());
  return exit_success;
}

}  // namespace

Command add_sweep_command(CLI::App& parent) {
  auto options = std::make_shared<SweepOptions>();
  CLI::App* app =
      parent.add_subcommand("sweep", "Write a precision-sweep report (what each precision costs and loses)");
  app->footer(
      "Runs the corpus at each --precision (default all three; or reads an earlier `mpshade conform --json`\n"
      "with --from) and writes DIR/precision_sweep.md and DIR/precision_sweep.json: per precision and category,\n"
      "passes, pixels filled, GPU time and its ratio to fp32, FLIP and max-abs quantiles against the reference,\n"
      "cases with NaN or Inf, and the cases that lose most. Failing cases are reported, not fatal.\n"
      "Exit status: 0 report written, 1 the corpus or --from file could not be read or the report written,\n"
      "2 usage errors.");
  add_corpus_options(*app, options->corpus);
  app->add_option("--from", options->from, "Summarise this `mpshade conform --json` file instead of running")
      ->type_name("RESULTS.json");
  app->add_option("--worst", options->worst, "Cases listed per precision under 'largest losses'")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app->add_option("-o", options->output, "Folder for precision_sweep.md and precision_sweep.json")
      ->required()
      ->type_name("DIR");
  return Command{app, [options] { return run_sweep(*options); }};
}

}  // namespace mpshade::cli
