// The corpus-run options shared by conform and sweep, and the progress line (see corpus_options.h).
#include "cli/corpus_options.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "cli/compiler_options.h"
#include "conformance/runner/case_report.h"
#include "core/support/precision.h"

namespace mpshade::cli {

void add_corpus_options(CLI::App& app, CorpusOptions& options) {
  app.add_option("--corpus", options.corpus, "Corpus folder")->capture_default_str()->type_name("DIR");
  add_target_option(app, options.target);
  app.add_option("--precision", options.precisions, "rgba8, fp16 or fp32 (repeatable; default all three)")
      ->check(CLI::IsMember({"rgba8", "fp16", "fp32"}));
  app.add_option("--filter", options.filter, "Only cases whose name ID/PRECISION matches this regular expression")
      ->type_name("REGEX");
  app.add_flag("--quick", options.quick, "Only the tests marked 'quick: yes' (the conformance.quick label)");
  app.add_option("-j", options.jobs, "Worker processes")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--timeout", options.timeout_seconds,
                 "Seconds one case may take before its worker is killed and the case is a 'timeout' (0: none)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str()
      ->type_name("S");
  app.add_option("--memory-limit", options.memory_limit_gib,
                 "Address space of one worker in GiB; past it a case is a 'resource-error' (default: the machine's "
                 "memory shared among the workers, at most 16; none in an AddressSanitizer build)")
      ->check(CLI::Range(0.25, 4096.0))
      ->type_name("GIB");
  app.add_option("--shard", options.shard,
                 "Run only part I of N of the selected tests (1-based). GTEST_TOTAL_SHARDS and GTEST_SHARD_INDEX, "
                 "when set, pick a part first and --shard divides that part")
      ->type_name("I/N");
  app.add_option("--shard-times", options.shard_times,
                 "Balance the shards by the case times of this earlier `conform --json` run (every shard must get "
                 "the same file)")
      ->type_name("RUN.json");
}

std::optional<std::string> corpus_run_options(const CorpusOptions& options, conformance::CorpusRunOptions& run) {
  run.corpus = options.corpus;
  run.target = options.target;
  for (const std::string& name : options.precisions) run.precisions.push_back(*parse_precision(name));
  run.filter = options.filter;
  run.quick = options.quick;
  run.jobs = options.jobs;
  run.timeout_seconds = options.timeout_seconds;
  if (built_with_address_sanitizer() && options.memory_limit_gib > 0) {
    // The runner sets no RLIMIT_AS in such a build (supervised_run.cpp): say so rather than ignore the option.
    return "--memory-limit: this mpshade is built with AddressSanitizer, whose shadow memory needs terabytes of "
           "address space, so a worker's address space cannot be limited; leave the option out";
  }
  run.memory_limit_bytes = options.memory_limit_gib > 0
                               ? static_cast<long long>(options.memory_limit_gib * 1024.0 * 1024.0 * 1024.0)
                               : default_memory_limit_bytes(options.jobs);
  // A machine's part first (the CI system's GoogleTest variables), then --shard within it.
  auto environment_shard = conformance::shard_from_environment();
  if (const auto* problem = std::get_if<std::string>(&environment_shard)) return *problem;
  if (const auto& shard = std::get<std::optional<conformance::Shard>>(environment_shard)) run.shards.push_back(*shard);
  if (!options.shard.empty()) {
    auto shard = conformance::parse_shard(options.shard);
    if (const auto* problem = std::get_if<std::string>(&shard)) return *problem;
    run.shards.push_back(std::get<conformance::Shard>(shard));
  }
  if (!options.shard_times.empty()) {
    auto read = conformance::read_run_document(options.shard_times);
    if (const auto* problem = std::get_if<std::string>(&read)) return "--shard-times " + *problem;
    for (const conformance::CaseResult& result : std::get<conformance::RunDocument>(read).cases)
      run.shard_seconds[result.test_id] +=
          (result.reference_milliseconds + result.render_milliseconds + result.metrics_milliseconds) / 1e3;
  }
  return std::nullopt;
}

bool built_with_address_sanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

long long default_memory_limit_bytes(int jobs) {
  const long long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGE_SIZE);
  const long long gib = 1024LL * 1024 * 1024;
  long long share = pages > 0 && page_size > 0 ? pages * page_size / std::max(1, jobs) : 8 * gib;
  return std::clamp(share, 2 * gib, 16 * gib);
}

ProgressLine::ProgressLine() : terminal_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

void ProgressLine::update(std::size_t done, std::size_t total, std::size_t unexpected, bool rerun) {
  if (!terminal_) return;
  auto now = std::chrono::steady_clock::now();
  // Redrawing costs a write per case; a few times a second is enough for a person to read.
  if (drawn_ && done != total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string estimate = "--:--";
  if (done > 0 && done < total) {
    int left = static_cast<int>(elapsed / static_cast<double>(done) * static_cast<double>(total - done) + 0.5);
    char text[32];
    std::snprintf(text, sizeof text, "%d:%02d", left / 60, left % 60);
    estimate = text;
  } else if (done == total) {
    estimate = "0:00";
  }
  std::fprintf(stderr, "\r\033[K%s[%zu/%zu] %zu unexpected · %s left", rerun ? "rerun " : "", done, total, unexpected,
               estimate.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::print_above(const std::string& text) {
  if (!terminal_) return;
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  if (!text.empty() && text.back() != '\n') std::fputc('\n', stderr);
  drawn_ = false;
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (terminal_ && drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
  std::fflush(stderr);
}

}  // namespace mpshade::cli
