// mpshade perf passcount: the pass-count gate. Compiles every corpus test at every precision (no OpenGL) and
// compares the counts with the checked-in baseline: a count above its line fails, a lower one passes and prints
// the line to update, and tests added to or missing from the baseline are reported (perf/pass_count_gate.h).
#include <chrono>
#include <cstdio>
#include <memory>
#include <set>

#include "cli/exit_codes.h"
#include "cli/perf_commands.h"
#include "core/support/output_file.h"
#include "perf/pass_count_gate.h"

namespace mpshade::cli {

namespace {

struct PasscountOptions {
  std::string corpus = "corpus";
  std::string baseline = "perf/baselines/passcounts.txt";
  bool update = false;
  std::string json;
};

std::string where_of(const perf::PassCountChange& change) {
  return change.test + " " + change.target + " " + change.precision;
}

int run_passcount(const PasscountOptions& options) {
  const char* command = "passcount";
  const auto start = std::chrono::steady_clock::now();
  auto counted = perf::count_corpus_passes(options.corpus);
  if (const auto* problem = std::get_if<std::string>(&counted)) return perf_error(command, *problem);
  const perf::CorpusPassCounts& corpus = std::get<perf::CorpusPassCounts>(counted);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!corpus.errors.empty()) {
    for (const std::string& error : corpus.errors) std::fprintf(stderr, "%s\n", error.c_str());
    return perf_error(command, std::to_string(corpus.errors.size()) +
                                   " case(s) could not be compiled (above); nothing was compared or written");
  }
  std::set<std::string> tests;
  for (const perf::PassCount& count : corpus.counts) tests.insert(count.test);
  std::printf("compiled %zu cases of %zu tests in '%s' in %.1f s\n", corpus.counts.size(), tests.size(),
              options.corpus.c_str(), seconds);

  if (!options.json.empty() &&
      !write_text_file_atomically(options.json, perf::pass_count_json(corpus.counts, options.corpus).dump(1) + "\n"))
    return perf_error(command, "--json '" + options.json + "': cannot write the file");

  std::vector<perf::PassCount> baseline;
  bool have_baseline = true;
  auto read = perf::read_baseline(options.baseline);
  if (const auto* problem = std::get_if<std::string>(&read)) {
    if (!options.update) return perf_error(command, *problem);
    have_baseline = false;
  } else {
    baseline = std::get<std::vector<perf::PassCount>>(read);
  }
  const perf::GateResult gate = perf::compare_pass_counts(baseline, corpus.counts);
  if (have_baseline) {
    for (const perf::PassCountChange& change : gate.rises)
      std::printf("ROSE %s: baseline %d, now %d passes\n", where_of(change).c_str(), *change.baseline, *change.current);
    for (const perf::PassCountChange& change : gate.drops)
      std::printf("fell %s: baseline %d, now %d passes; update the baseline line to: %s\n", where_of(change).c_str(),
                  *change.baseline, *change.current,
                  perf::baseline_line(change.test, change.target, change.precision, *change.current).c_str());
    for (const perf::PassCountChange& change : gate.added)
      std::printf("NEW %s: %d passes, not in the baseline; add the line: %s\n", where_of(change).c_str(),
                  *change.current,
                  perf::baseline_line(change.test, change.target, change.precision, *change.current).c_str());
    for (const perf::PassCountChange& change : gate.removed)
      std::printf("gone %s: in the baseline (%d passes), not in the corpus; remove its line\n",
                  where_of(change).c_str(), *change.baseline);
    std::printf("%zu rose, %zu fell, %zu new, %zu gone (against %s)\n", gate.rises.size(), gate.drops.size(),
                gate.added.size(), gate.removed.size(), options.baseline.c_str());
  }
  if (options.update) {
    if (!write_text_file_atomically(options.baseline, perf::baseline_text(corpus.counts)))
      return perf_error(command, "--baseline '" + options.baseline + "': cannot write the file");
    std::printf("wrote %s (%zu counts)\n", options.baseline.c_str(), corpus.counts.size());
    return exit_success;
  }
  if (!gate.passed()) {
    std::printf(
        "mpshade perf passcount: FAILED: %s; if that is intended, run 'mpshade perf passcount --update' and "
        "commit %s\n",
        gate.rises.empty() ? "tests are missing from the baseline" : "a pass count rose", options.baseline.c_str());
    return exit_failure;
  }
  std::printf("mpshade perf passcount: passed\n");
  return exit_success;
}

}  // namespace

Command add_perf_passcount_command(CLI::App& perf) {
  auto options = std::make_shared<PasscountOptions>();
  CLI::App* app = perf.add_subcommand("passcount", "Fail when a corpus test's pass count rises above the baseline");
  app->footer(
      "Compiles every test of the corpus at rgba8, fp16 and fp32 for every target, and for glsl under\n"
      "--limits instructions=20,textures=2,temporaries=4 (compile only, no OpenGL), and compares each pass\n"
      "count with the baseline, one line 'TEST TARGET PRECISION PASSES' per count.\n"
      "A count above its line fails (ROSE); a lower one passes and prints the line to update (fell); a test\n"
      "not in the baseline fails (NEW: no test escapes the gate); a baseline line whose test is gone is\n"
      "reported (gone). --update rewrites the baseline with the counts. --json writes the counts for\n"
      "`mpshade perf record`.\n"
      "Exit status: 0 passed (or baseline updated), 1 a count rose, a test is missing from the baseline, a test\n"
      "did not compile or a file could not be read or written, 2 usage errors.");
  app->add_option("--corpus", options->corpus, "Corpus folder")->capture_default_str()->type_name("DIR");
  app->add_option("--baseline", options->baseline, "The baseline file")->capture_default_str()->type_name("FILE");
  app->add_flag("--update", options->update, "Rewrite the baseline with the counts found (exit 0)");
  app->add_option("--json", options->json, "Write the counts as JSON (for mpshade perf record)")->type_name("OUT.json");
  return {app, [options] { return run_passcount(*options); }};
}

}  // namespace mpshade::cli
