// mpshade sweep: the precision-sweep report — a corpus run at every precision (or the JSON of an earlier
// `mpshade conform --json`), summarised as what each precision costs and what it loses
// (reports/precision_sweep.h), written as Markdown and JSON.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/exit_codes.h"
#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_run.h"
#include "core/support/input_file.h"
#include "core/support/output_file.h"
#include "reports/precision_sweep.h"

namespace mpshade::cli {

namespace {

struct SweepOptions {
  std::string corpus = "corpus";
  std::vector<std::string> precisions;
  std::string filter;
  bool quick = false;
  int jobs = 1;
  std::string from;
  std::string output;
  int worst = 10;
};

int error(const std::string& message) {
  std::fprintf(stderr, "mpshade sweep: error: %s\n", message.c_str());
  return exit_failure;
}

// The cases of an `mpshade conform --json` file; an empty optional and `problem` set when it is not one.
std::optional<std::vector<conformance::CaseResult>> read_results(const std::string& path, std::string& corpus,
                                                                 std::string& problem) {
  std::string text;
  if (std::optional<std::string> unreadable = read_input_file(path, text)) {
    problem = "--from '" + path + "': cannot read the file: " + *unreadable;
    return std::nullopt;
  }
  try {
    nlohmann::json document = nlohmann::json::parse(text);
    std::vector<conformance::CaseResult> results;
    for (const nlohmann::json& entry : document.at("cases")) results.push_back(conformance::case_from_json(entry));
    if (document.contains("corpus")) corpus = document["corpus"].get<std::string>();
    return results;
  } catch (const nlohmann::json::exception& failure) {
    problem = "--from '" + path + "': not the JSON of mpshade conform --json (" + failure.what() + ")";
    return std::nullopt;
  }
}

int run_sweep(const SweepOptions& options) {
  std::vector<conformance::CaseResult> results;
  std::string corpus = options.corpus;
  // The folder is checked before the corpus runs (minutes), not after.
  std::error_code failure;
  if (std::filesystem::exists(options.output, failure) && !std::filesystem::is_directory(options.output, failure))
    return error("-o '" + options.output + "': exists and is not a folder: give a folder for the report");
  if (!options.from.empty()) {
    std::string problem;
    auto read = read_results(options.from, corpus, problem);
    if (!read) return error(problem);
    results = std::move(*read);
    if (results.empty()) return error("--from '" + options.from + "': holds no cases");
  } else {
    conformance::CorpusRunOptions run;
    run.corpus = options.corpus;
    for (const std::string& name : options.precisions) run.precisions.push_back(*parse_precision(name));
    run.filter = options.filter;
    run.quick = options.quick;
    run.jobs = options.jobs;
    run.report_failures = false;  // failures are part of the report, not news
    auto outcome = conformance::run_corpus(run);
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
  app->add_option("--corpus", options->corpus, "Corpus folder")->capture_default_str()->type_name("DIR");
  app->add_option("--precision", options->precisions, "rgba8, fp16 or fp32 (repeatable; default all three)")
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}));
  app->add_option("--filter", options->filter, "Only cases whose name ID/PRECISION matches this regular expression")
      ->type_name("REGEX");
  app->add_flag("--quick", options->quick, "Only the tests marked 'quick: yes'");
  app->add_option("-j", options->jobs, "Worker processes")->check(CLI::Range(1, 64))->capture_default_str();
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
