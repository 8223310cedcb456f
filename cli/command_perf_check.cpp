// mpshade perf check and mpshade perf compare: the regression check (perf/regression_check.h), of the latest run
// of the perf history against the earlier ones, or of one Google Benchmark JSON file against another.
#include <cstdio>
#include <memory>

#include "cli/exit_codes.h"
#include "cli/perf_commands.h"
#include "perf/history_database.h"
#include "perf/run_inputs.h"

namespace mpshade::cli {

namespace {

struct HistoryCheckCliOptions {
  std::string database;
  perf::HistoryCheckOptions history;
  CheckOptions check;
};

int run_check(const HistoryCheckCliOptions& options) {
  const std::string path = perf::default_history_path(options.database);
  try {
    perf::HistoryDatabase database(path, perf::HistoryDatabase::Mode::read_only);
    auto outcome = perf::check_history(database, options.history, options.check.settings);
    if (const auto* message = std::get_if<std::string>(&outcome)) {
      std::printf("%s\nmpshade perf check: passed (nothing to compare)\n", message->c_str());
      return exit_success;
    }
    return report_check(std::get<perf::CheckReport>(outcome), options.check, "check");
  } catch (const perf::HistoryError& failure) {
    return perf_error("check", failure.what());
  }
}

struct CompareOptions {
  std::string old_file, new_file;
  CheckOptions check;
};

perf::SeriesValues series_of(const perf::RunInput& input) {
  perf::SeriesValues values;
  for (const perf::Sample& sample : input.samples) values[{sample.benchmark, sample.metric}].push_back(sample.value);
  return values;
}

int run_compare(const CompareOptions& options) {
  perf::CheckReport report;
  try {
    const perf::RunInput old_input = perf::read_run_input(options.old_file);
    const perf::RunInput new_input = perf::read_run_input(options.new_file);
    for (const perf::RunInput* input : {&old_input, &new_input})
      if (input->kind != perf::InputKind::benchmark)
        return perf_error("compare", input->path + ": a " + perf::input_kind_name(input->kind) +
                                         " file, not Google Benchmark JSON (record it and use `mpshade perf check`)");
    perf::compare_benchmarks(series_of(old_input), series_of(new_input), options.check.settings, report);
  } catch (const perf::InputError& failure) {
    return perf_error("compare", failure.what());
  }
  report.old_label = options.old_file;
  report.new_label = options.new_file;
  return report_check(report, options.check, "compare");
}

}  // namespace

Command add_perf_check_command(CLI::App& perf) {
  auto options = std::make_shared<HistoryCheckCliOptions>();
  CLI::App* app = perf.add_subcommand("check", "Compare the latest recorded run with the earlier ones");
  app->footer(
      "Compares run R (default the latest) per benchmark and metric with the most recent earlier run on the\n"
      "same machine and build configuration that has it (--window K: pooled over the K most recent; --against\n"
      "R0: run R0 only). A series regresses when the two-sided Mann-Whitney U test gives p < --alpha, each side\n"
      "has at least --min-repetitions values and the median moved by at least --min-effect in the direction\n"
      "the metric counts as worse (time up, MPix_per_s down). Pass counts and conformance fail/error counts\n"
      "regress whenever they rise. perf/README.md argues the thresholds.\n"
      "Exit status: 0 no regression, 1 a regression, or series with too few repetitions (unless\n"
      "--accept-few-repetitions), or an unreadable history; 2 usage errors. A first run passes.");
  add_database_option(*app, options->database);
  app->add_option("--run", options->history.run, "The run to check (default the latest)")
      ->check(CLI::PositiveNumber)
      ->type_name("R");
  CLI::Option* against = app->add_option("--against", options->history.against, "Compare with this run only")
                             ->check(CLI::PositiveNumber)
                             ->type_name("R0");
  app->add_option("--window", options->history.window, "Pool each series over this many earlier runs")
      ->check(CLI::Range(1, 1000))
      ->type_name("K")
      ->excludes(against);
  add_check_options(*app, options->check);
  return {app, [options] { return run_check(*options); }};
}

Command add_perf_compare_command(CLI::App& perf) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* app = perf.add_subcommand("compare", "Compare two Google Benchmark JSON files (no history needed)");
  app->footer(
      "The check of `mpshade perf check` for OLD.json against NEW.json, both written by a Google Benchmark\n"
      "suite with --benchmark_out (or --benchmark_format=json) and --benchmark_repetitions=9 or more.\n"
      "Exit status: 0 no regression, 1 a regression, too few repetitions (unless --accept-few-repetitions) or a\n"
      "file that cannot be read, 2 usage errors.");
  app->add_option("OLD.json", options->old_file, "The earlier results")->required();
  app->add_option("NEW.json", options->new_file, "The later results")->required();
  add_check_options(*app, options->check);
  return {app, [options] { return run_compare(*options); }};
}

}  // namespace mpshade::cli
