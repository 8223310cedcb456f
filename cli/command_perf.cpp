// mpshade perf: the perf tracking commands — the pass-count gate, recording runs into the perf history, the
// regression check (from the history or two benchmark files) and the dashboard — and the options they share.
#include <cstdio>
#include <memory>
#include <vector>

#include "cli/exit_codes.h"
#include "cli/perf_commands.h"

namespace mpshade::cli {

void add_database_option(CLI::App& app, std::string& database) {
  app.add_option("--db", database,
                 "The perf history (SQLite); default $MPSHADE_PERF_DB, else build/perf/history.sqlite")
      ->type_name("PATH");
}

void add_check_options(CLI::App& app, CheckOptions& options) {
  app.add_option("--alpha", options.settings.alpha, "Significance level of the two-sided Mann-Whitney U test")
      ->check(CLI::Range(1e-9, 0.5))
      ->capture_default_str();
  app.add_option("--min-effect", options.settings.minimum_effect,
                 "Smallest relative change of the median that can be a regression (0.05 = 5%)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  app.add_option("--min-repetitions", options.settings.minimum_repetitions,
                 "Repetitions each side needs before a series is judged")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_flag("--accept-few-repetitions", options.accept_few_repetitions,
               "Series with too few repetitions are warnings only (exit 0 unless something regressed)");
  app.add_flag("--all", options.all_series, "List the unchanged series too");
}

int report_check(const perf::CheckReport& report, const CheckOptions& options, const char* command) {
  std::fputs(perf::check_report_text(report, options.settings, options.all_series).c_str(), stdout);
  if (report.has_regression()) {
    std::printf("mpshade perf %s: FAILED: a regression (listed above as REGRESSION)\n", command);
    return exit_failure;
  }
  if (report.count(perf::Verdict::too_few_repetitions) > 0 && !options.accept_few_repetitions) {
    std::printf(
        "mpshade perf %s: FAILED: some series have too few repetitions to be judged, so no regression can be ruled "
        "out; run the benchmarks with --benchmark_repetitions=%d or more, or pass --accept-few-repetitions\n",
        command, options.settings.minimum_repetitions);
    return exit_failure;
  }
  std::printf("mpshade perf %s: passed\n", command);
  return exit_success;
}

int perf_error(const char* command, const std::string& message) {
  std::fprintf(stderr, "mpshade perf %s: error: %s\n", command, message.c_str());
  return exit_failure;
}

Command add_perf_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("perf", "Pass-count gate, perf history, regression check and dashboard");
  app->require_subcommand(0, 1);
  app->footer(
      "A run is what `perf record` stores at once: Google Benchmark, passcount, conform and sweep JSON files.\n"
      "Run 'mpshade perf SUBCOMMAND --help' for the options of one; perf/README.md documents it all.");
  auto subcommands = std::make_shared<std::vector<Command>>(std::vector<Command>{
      add_perf_passcount_command(*app), add_perf_record_command(*app), add_perf_check_command(*app),
      add_perf_compare_command(*app), add_perf_dashboard_command(*app), add_perf_partition_command(*app)});
  return {app, [subcommands] {
            for (const Command& command : *subcommands)
              if (command.app->parsed()) return command.run();
            std::fprintf(stderr,
                         "mpshade perf: error: no perf subcommand given\n"
                         "hint: run 'mpshade perf --help' for passcount, record, check, compare and dashboard\n");
            return static_cast<int>(exit_usage);
          }};
}

}  // namespace mpshade::cli
