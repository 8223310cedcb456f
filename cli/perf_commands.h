// The sub-subcommands of `mpshade perf` (cli/command_perf.cpp groups them), and the options several share.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "cli/command.h"
#include "perf/regression_check.h"

namespace mpshade::cli {

Command add_perf_passcount_command(CLI::App& perf);
Command add_perf_partition_command(CLI::App& perf);
Command add_perf_record_command(CLI::App& perf);
Command add_perf_check_command(CLI::App& perf);
Command add_perf_compare_command(CLI::App& perf);
Command add_perf_dashboard_command(CLI::App& perf);

// --db PATH, documented with its fallbacks ($MPSHADE_PERF_DB, build/perf/history.sqlite).
void add_database_option(CLI::App& app, std::string& database);

// The regression check's thresholds and the handling of too few repetitions (check and compare).
struct CheckOptions {
  perf::CheckSettings settings;
  bool accept_few_repetitions = false;
  bool all_series = false;
};
void add_check_options(CLI::App& app, CheckOptions& options);
// Prints the report; the exit status: 1 on a regression, 1 on too few repetitions unless accepted, else 0.
int report_check(const perf::CheckReport& report, const CheckOptions& options, const char* command);

// "mpshade perf SUB: error: MESSAGE" on stderr; returns exit_failure.
int perf_error(const char* command, const std::string& message);

}  // namespace mpshade::cli
