// mpshade_mutation: the mutation score of the corpus (mutation_run.h). Runs the corpus unmutated, generates the
// single mutants of the gl12 rule table and of the executor's GL state, runs each on the cases that exercise it,
// prints the kill table (markdown) and writes it with --markdown and --json. Exits 0, or 1 when --require-score
// is not met at some precision, 2 on a usage error, 3 on an internal error.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <regex>
#include <utility>

#include "conformance/mutation/mutation_run.h"
#include "core/support/internal_error.h"
#include "core/support/output_file.h"
#include "core/support/user_error.h"

namespace {

using namespace mpshade;

int run(int argc, char** argv) {
  CLI::App app{
      "mpshade_mutation: the corpus's mutation score. Single mutants of the gl12 rule table (operand swaps, what each "
      "rule's passes set) and of the GL state the executor sets, each run on the corpus cases that exercise it; the "
      "kill table per precision and category, with the survivors named."};
  conformance::mutation::MutationRunOptions options;
  std::string markdown, json;
  double required = 0;
  app.add_option("--corpus", options.corpus, "The corpus folder")->capture_default_str();
  app.add_option("-j", options.jobs, "Worker processes")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--filter", options.filter, "Only the cases whose ID/PRECISION matches this ECMAScript regex");
  app.add_option("--mutants", options.mutant_filter, "Only the mutants whose name matches this ECMAScript regex");
  app.add_option("--cases-per-cell", options.cases_per_cell,
                 "Cases a mutant runs at most per precision and category (spread over those that exercise it)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--equivalence-cases", options.equivalence_cases,
                 "Cases per precision and category a mutant that changed no image runs before it counts as equivalent")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--timeout", options.timeout_seconds, "Seconds one case may take (0: none)")->capture_default_str();
  app.add_option("--markdown", markdown, "Write the kill table (markdown) to this file");
  app.add_option("--json", json, "Write the kill table and every mutant's cells (JSON) to this file");
  app.add_option("--require-score", required,
                 "Exit 1 when the score (killed / output-changing) is below this fraction at some precision")
      ->check(CLI::Range(0.0, 1.0));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int status = app.exit(error);
    if (status != 0) std::cerr << "hint: mpshade_mutation --help\n";
    return status == 0 ? 0 : 2;
  }
  for (const auto& [option, pattern] : {std::pair{"--filter", options.filter}, {"--mutants", options.mutant_filter}}) {
    try {
      std::regex checked(pattern, std::regex::ECMAScript);
    } catch (const std::regex_error& error) {
      std::cerr << "mpshade_mutation: error: " << option << " '" << pattern
                << "' is not an ECMAScript regular expression (" << error.what()
                << ")\nhint: e.g. --filter '^smoke/' or --mutants 'glBlendFunc'\n";
      return 2;
    }
  }
  std::vector<PlannedOutput> outputs;
  if (!markdown.empty()) outputs.push_back({"--markdown", markdown});
  if (!json.empty()) outputs.push_back({"--json", json});
  if (auto problem = check_outputs(outputs, {options.corpus})) {
    std::cerr << "mpshade_mutation: error: " << *problem << "\n";
    return 2;
  }
  options.progress = [](const std::string& line) { std::cerr << "mpshade_mutation: " << line << "\n"; };
  auto outcome = conformance::mutation::run_mutation(options);
  if (const auto* failure = std::get_if<std::string>(&outcome)) {
    std::cerr << "mpshade_mutation: error: " << *failure << "\n";
    return 1;
  }
  const auto& report = std::get<conformance::mutation::MutationReport>(outcome);
  const std::string table = conformance::mutation::kill_table_markdown(report);
  std::cout << table;
  if (!markdown.empty()) write_file_atomically(markdown, table);
  if (!json.empty()) write_file_atomically(json, conformance::mutation::kill_table_json(report).dump(1) + "\n");
  const double lowest = conformance::mutation::lowest_score(report);
  if (lowest < required) {
    std::cerr << "mpshade_mutation: the lowest score " << lowest << " is below --require-score " << required << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const mpshade::InternalError& error) {
    std::cerr << "mpshade_mutation: internal error: " << error.what() << "\n";
    return 3;
  } catch (const mpshade::UserError& error) {
    std::cerr << "mpshade_mutation: error: " << error.what() << "\n";
    return 1;
  }
}
