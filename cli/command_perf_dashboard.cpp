// mpshade perf dashboard: writes the perf history as a static site (perf/dashboard.h) to open in a browser.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/exit_codes.h"
#include "cli/perf_commands.h"
#include "perf/dashboard.h"

namespace mpshade::cli {

namespace {

struct DashboardOptions {
  std::string database;
  std::string output;
};

int run_dashboard(const DashboardOptions& options) {
  const std::string path = perf::default_history_path(options.database);
  try {
    perf::HistoryDatabase database(path, perf::HistoryDatabase::Mode::read_only);
    const std::string problem = perf::write_dashboard(database, path, options.output);
    if (!problem.empty()) return perf_error("dashboard", problem);
    std::printf("wrote %s (%zu runs); open it in a browser\n",
                (std::filesystem::path(options.output) / "index.html").c_str(), database.runs().size());
    return exit_success;
  } catch (const perf::HistoryError& failure) {
    return perf_error("dashboard", failure.what());
  }
}

}  // namespace

Command add_perf_dashboard_command(CLI::App& perf) {
  auto options = std::make_shared<DashboardOptions>();
  CLI::App* app = perf.add_subcommand("dashboard", "Write the perf history as a static web page");
  app->footer(
      "Writes DIR/index.html with its script, styles, data (data.js) and Chart.js (copied from Debian's\n"
      "libjs-chart.js): no network access is needed to view it. It shows the latest check, rate metrics\n"
      "against precision per pass kind, trends per metric across runs with a min-max band and the regressions\n"
      "`mpshade perf check` flags, conformance summaries, and the pass counts with their deltas.\n"
      "Exit status: 0 written, 1 the history could not be read or the site written, 2 usage errors.");
  add_database_option(*app, options->database);
  app->add_option("-o", options->output, "Folder of the site")->required()->type_name("DIR");
  return {app, [options] { return run_dashboard(*options); }};
}

}  // namespace mpshade::cli
