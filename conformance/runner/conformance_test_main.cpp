// The GoogleTest conformance runner: one case per test file × precision, named
//   Quick.<id>/<precision>   for tests marked "quick: yes" (label conformance.quick), else
//   Corpus.<id>/<precision>
// and registered with gtest_discover_tests, so ctest runs and labels each case on its own
// (conformance/CMakeLists.txt). A case passes when the multipass image meets the test's bound for that
// precision against the fp64 reference, or is a declared divergence whose bounds hold; on failure it prints
// every metric and the commands that reproduce it, and writes reference, result and FLIP heatmap images.
//
// Environment: MPSHADE_CORPUS (default: the source tree's corpus/), MPSHADE_CONFORMANCE_ARTIFACTS (where
// failure images go; default: the build tree's conformance-failures/).
//
// ctest starts one process per case with --gtest_filter=<one name>: then only that case's test file is
// read, so a case costs its own work and not the whole corpus's.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "conformance/runner/case_runner.h"
#include "conformance/runner/corpus_index.h"

namespace mpshade::conformance {
namespace {

std::string environment_or(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return value && *value ? value : fallback;
}

CaseRunner& process_runner() {
  static std::unique_ptr<CaseRunner> runner =
      std::make_unique<CaseRunner>(environment_or("MPSHADE_CONFORMANCE_ARTIFACTS", MPSHADE_DEFAULT_ARTIFACTS));
  return *runner;
}

class ConformanceCase : public testing::Test {
 public:
  ConformanceCase(std::string path, std::string id, Precision precision)
      : path_(std::move(path)), id_(std::move(id)), precision_(precision) {}

  void TestBody() override {
    auto read = testfile::read_test_file(path_);
    if (const auto* failure = std::get_if<testfile::ReadFailure>(&read)) FAIL() << failure->render();
    const testfile::TestFile& test = std::get<testfile::TestFile>(read);
    CaseResult result = process_runner().run(test, id_, precision_);
    std::string metrics;
    if (result.evaluation) {
      for (const auto& [metric, value] : result.evaluation->metrics)
        metrics += "  " + std::string(testfile::metric_name(metric)) + " = " + std::to_string(value) + "\n";
    }
    std::printf(
        "%s at %s: %s, %d passes, %lld pixels filled; reference %.1f ms, compile + first frame %.1f ms, metrics %.1f "
        "ms\n%s",
        id_.c_str(), std::string(precision_name(precision_)).c_str(),
        std::string(case_status_name(result.status)).c_str(), result.pass_count, result.pixels_filled,
        result.reference_milliseconds, result.render_milliseconds, result.metrics_milliseconds, metrics.c_str());
    if (result.status == CaseStatus::expected_divergence)
      std::printf("expected divergence: %s\n", result.divergence->c_str());
    if (result.status == CaseStatus::pass || result.status == CaseStatus::expected_divergence) return;
    std::string artifacts;
    for (const std::string& artifact : result.artifacts) artifacts += "  " + artifact + "\n";
    ADD_FAILURE() << test.path << ": " << test.purpose << "\n"
                  << result.message << (artifacts.empty() ? "" : "images:\n" + artifacts)
                  << "reproduce: " << result.reproduce;
  }

 private:
  std::string path_, id_;
  Precision precision_;
};

// The one test name ctest asked for, when the filter is exactly one name (no wildcard, no list).
std::optional<std::string> single_test_filter(const std::string& filter) {
  if (filter.empty() || filter.find_first_of("*?:-") != std::string::npos) return std::nullopt;
  return filter;
}

int register_cases() {
  std::string root = environment_or("MPSHADE_CORPUS", MPSHADE_DEFAULT_CORPUS);
  CorpusListing listing = list_corpus(root);
  for (const std::string& error : listing.errors) std::fprintf(stderr, "%s\n", error.c_str());
  if (!listing.errors.empty()) return 1;
  std::optional<std::string> only = single_test_filter(GTEST_FLAG_GET(filter));
  for (const CorpusEntry& entry : listing.entries) {
    for (Precision precision : all_precisions) {
      std::string name = entry.id + "/" + std::string(precision_name(precision));
      // With a single-name filter, a file other than the one named is not read at all.
      if (only && only->substr(only->find('.') + 1) != name) continue;
      bool quick = false;
      auto read = testfile::read_test_file(entry.path);
      if (const auto* test = std::get_if<testfile::TestFile>(&read)) quick = test->quick;
      // An unreadable file is still registered (as Corpus.*): its case fails with the reader's errors.
      const char* suite = quick ? "Quick" : "Corpus";
      testing::RegisterTest(suite, name.c_str(), nullptr, nullptr, entry.path.c_str(), 1,
                            [path = entry.path, id = entry.id, precision]() -> testing::Test* {
                              return new ConformanceCase(path, id, precision);
                            });
    }
  }
  return 0;
}

}  // namespace
}  // namespace mpshade::conformance

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (mpshade::conformance::register_cases() != 0) return 1;
  return RUN_ALL_TESTS();
}
