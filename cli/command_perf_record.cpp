// mpshade perf record: stores Google Benchmark, `perf passcount --json`, `conform --json` and `sweep` JSON files
// as one run of the perf history (commit, date, machine, build configuration). Every file is read and checked
// before the database is touched, and the run is written in one transaction: all of it lands or none.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <regex>
#include <set>

#include "cli/exit_codes.h"
#include "cli/perf_commands.h"
#include "core/support/build_info.h"
#include "perf/history_database.h"

namespace mpshade::cli {

namespace {

struct RecordOptions {
  std::string database;
  std::string commit;
  std::string machine;
  std::string build_configuration;
  std::string date;
  std::vector<std::string> files;
};

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == 0) return "unknown";
  return name;
}

// The build configuration a benchmark file names (a custom context field "mpshade_build_type"), if any.
std::string build_type_in(const std::vector<perf::RunInput>& inputs) {
  for (const perf::RunInput& input : inputs)
    if (input.context.contains("mpshade_build_type") && input.context["mpshade_build_type"].is_string())
      return input.context["mpshade_build_type"].get<std::string>();
  return "";
}

int run_record(const RecordOptions& options) {
  const char* command = "record";
  std::vector<perf::RunInput> inputs;
  try {
    for (const std::string& file : options.files) inputs.push_back(perf::read_run_input(file));
  } catch (const perf::InputError& failure) {
    return perf_error(command, std::string(failure.what()) + "; nothing was recorded");
  }
  perf::RunInfo run;
  run.commit = options.commit.empty() ? build_commit() : options.commit;
  run.machine = options.machine.empty() ? host_name() : options.machine;
  run.build_configuration = options.build_configuration;
  if (run.build_configuration.empty()) run.build_configuration = build_type_in(inputs);
  if (run.build_configuration.empty()) run.build_configuration = MPSHADE_BUILD_TYPE;
  run.date = options.date.empty() ? perf::utc_now() : options.date;
  const std::string path = perf::default_history_path(options.database);
  try {
    perf::HistoryDatabase database(path, perf::HistoryDatabase::Mode::read_write);
    run.id = database.record(run, inputs);
  } catch (const perf::InputError& failure) {
    return perf_error(command, std::string(failure.what()) + "; nothing was recorded");
  } catch (const perf::HistoryError& failure) {
    return perf_error(command, std::string(failure.what()) + "; nothing was recorded");
  }
  std::printf("recorded run %lld into %s: commit %s, %s, machine %s, %s\n", run.id, path.c_str(), run.commit.c_str(),
              run.date.c_str(), run.machine.c_str(), run.build_configuration.c_str());
  for (const perf::RunInput& input : inputs) {
    std::set<std::string> benchmarks;
    for (const perf::Sample& sample : input.samples) benchmarks.insert(sample.benchmark);
    if (input.kind == perf::InputKind::passcount) {
      std::printf("  %s (passcount): %zu pass counts\n", input.path.c_str(), input.pass_counts.size());
    } else {
      std::printf("  %s (%s): %zu %s, %zu values\n", input.path.c_str(), perf::input_kind_name(input.kind),
                  benchmarks.size(), input.kind == perf::InputKind::benchmark ? "benchmarks" : "summary rows",
                  input.samples.size());
    }
    for (const std::string& note : input.notes) std::printf("  note: %s\n", note.c_str());
  }
  return exit_success;
}

}  // namespace

Command add_perf_record_command(CLI::App& perf) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* app = perf.add_subcommand("record", "Store benchmark, pass-count and conformance JSON files as one run");
  app->footer(
      "Reads each FILE (Google Benchmark JSON from --benchmark_out or --benchmark_format=json, with every\n"
      "repetition; `mpshade perf passcount --json`; `mpshade conform --json`; `mpshade sweep`'s\n"
      "precision_sweep.json) and stores them as one run of the perf history, in one transaction. A malformed\n"
      "file is an error naming the file and the field, and nothing of the run is stored.\n"
      "Defaults: --commit the commit this mpshade was built from; --machine the host name; --build-config the\n"
      "benchmark files' 'mpshade_build_type' context field, else this mpshade's CMAKE_BUILD_TYPE; --date now (UTC).\n"
      "Exit status: 0 recorded, 1 a file or the database could not be read or written, 2 usage errors.");
  add_database_option(*app, options->database);
  app->add_option("--commit", options->commit, "The commit the measured build was made from")->type_name("C");
  app->add_option("--machine", options->machine, "The machine the run was measured on")->type_name("M");
  app->add_option("--build-config", options->build_configuration, "The measured build's configuration (Release…)")
      ->type_name("B");
  app->add_option("--date", options->date, "The run's date, UTC (default now)")
      ->type_name("YYYY-MM-DDTHH:MM:SSZ")
      ->check(CLI::Validator(
          [](std::string& value) {
            static const std::regex iso("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z");
            return std::regex_match(value, iso) ? std::string() : "expected YYYY-MM-DDTHH:MM:SSZ (UTC)";
          },
          "ISO 8601 UTC"));
  app->add_option("FILE.json", options->files, "The files of the run")->required();
  return {app, [options] { return run_record(*options); }};
}

}  // namespace mpshade::cli
