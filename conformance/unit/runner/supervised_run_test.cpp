// The corpus runner's supervision: a case that crashes, hangs or runs out of memory becomes its own verdict
// naming the case, its worker is replaced, and every other case is still run and reported, at one and at
// two workers. The workers run a case function made for the test (no GL): it crashes, hangs or allocates on
// cue, and otherwise returns a pass whose message records which process ran it.
#include "conformance/runner/supervised_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "conformance/runner/case_report.h"
#include "conformance/runner/corpus_run.h"
#include "core/support/internal_error.h"

namespace mpshade::conformance {
namespace {

using ::testing::HasSubstr;

WorkItem item(const std::string& id) { return {id + ".shader_test", id, {Precision::rgba8, Precision::fp32}}; }

// Misbehaves when the test id says so; a pass otherwise.
CaseFunctionFactory misbehaving_cases() {
  return [] {
    return [](const WorkItem& work, const CaseConfiguration& configuration) -> CaseResult {
      const Precision precision = configuration.precision;
      const bool at_fp32 = precision == Precision::fp32;
      if (work.id == "bad/segfault" && at_fp32) ::raise(SIGSEGV);
      if (work.id == "bad/abort") std::abort();
      if (work.id == "bad/hang" && at_fp32) std::this_thread::sleep_for(std::chrono::seconds(60));
      if (work.id == "bad/allocate") {
        std::vector<std::unique_ptr<char[]>> hoard;
        for (;;) {  // until the worker's address-space limit says no
          hoard.emplace_back(new char[64 << 20]);
          std::memset(hoard.back().get(), 1, 4096);
        }
      }
      if (work.id == "bad/assert") MPSHADE_ASSERT(1 + 1 == 3, "a deliberately broken invariant");
      CaseResult result;
      result.test_id = work.id;
      result.precision = precision;
      result.status = CaseStatus::pass;
      result.message = "ran in " + std::to_string(::getpid());
      return result;
    };
  };
}

const CaseResult& find(const std::vector<CaseResult>& results, const std::string& id, Precision precision) {
  for (const CaseResult& result : results)
    if (result.test_id == id && result.precision == precision) return result;
  throw std::runtime_error("no result for " + id);
}

class SupervisedRun : public ::testing::TestWithParam<int> {};

TEST_P(SupervisedRun, EveryBadCaseIsItsOwnVerdictAndEveryOtherCaseIsReported) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the asan build runs workers without an address-space limit (supervised_run.cpp)";
#endif
  std::vector<WorkItem> items = {item("good/a"),     item("bad/segfault"), item("good/b"), item("bad/abort"),
                                 item("good/c"),     item("bad/hang"),     item("good/d"), item("bad/allocate"),
                                 item("bad/assert"), item("good/e")};
  SupervisorOptions options;
  options.jobs = GetParam();
  options.timeout_seconds = 2;
  options.memory_limit_bytes = 1LL << 30;
  std::size_t reported = 0;
  options.on_result = [&](const CaseResult&, std::size_t done, std::size_t total) {
    ++reported;
    EXPECT_EQ(done, reported);
    EXPECT_EQ(total, 20u);
  };
  auto outcome = run_supervised(items, misbehaving_cases(), options);
  ASSERT_TRUE(std::holds_alternative<std::vector<CaseResult>>(outcome)) << std::get<std::string>(outcome);
  const auto& results = std::get<std::vector<CaseResult>>(outcome);
  ASSERT_EQ(results.size(), 20u);
  EXPECT_EQ(reported, 20u);
  // In item order, each item's precisions in order.
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(results[2 * i].test_id, items[i].id);
    EXPECT_EQ(results[2 * i].precision, Precision::rgba8);
    EXPECT_EQ(results[2 * i + 1].precision, Precision::fp32);
  }
  for (const char* good : {"good/a", "good/b", "good/c", "good/d", "good/e"})
    for (Precision precision : {Precision::rgba8, Precision::fp32})
      EXPECT_EQ(find(results, good, precision).status, CaseStatus::pass) << good;

  // A segfault at fp32: the rgba8 case before it passed in the same worker.
  EXPECT_EQ(find(results, "bad/segfault", Precision::rgba8).status, CaseStatus::pass);
  const CaseResult& segfault = find(results, "bad/segfault", Precision::fp32);
  EXPECT_EQ(segfault.status, CaseStatus::crash);
  EXPECT_THAT(segfault.message, HasSubstr("signal 11"));
  // An abort at the first precision: that case crashes, and the next precision runs in a new worker.
  EXPECT_EQ(find(results, "bad/abort", Precision::rgba8).status, CaseStatus::crash);
  EXPECT_THAT(find(results, "bad/abort", Precision::rgba8).message, HasSubstr("signal 6"));
  EXPECT_EQ(find(results, "bad/abort", Precision::fp32).status, CaseStatus::crash);
  EXPECT_EQ(find(results, "bad/hang", Precision::rgba8).status, CaseStatus::pass);
  const CaseResult& hang = find(results, "bad/hang", Precision::fp32);
  EXPECT_EQ(hang.status, CaseStatus::timeout);
  EXPECT_THAT(hang.message, HasSubstr("timeout of 2 s"));
  EXPECT_EQ(find(results, "bad/allocate", Precision::rgba8).status, CaseStatus::resource_error);
  EXPECT_EQ(find(results, "bad/assert", Precision::fp32).status, CaseStatus::crash);
  EXPECT_THAT(find(results, "bad/assert", Precision::fp32).message, HasSubstr("internal error of mpshade"));
  // Every verdict names how to run the case alone.
  EXPECT_THAT(segfault.reproduce, HasSubstr("--filter '^bad/segfault/fp32$'"));
}

INSTANTIATE_TEST_SUITE_P(Workers, SupervisedRun, ::testing::Values(1, 2));

TEST(SupervisedRun, AWorkerThatCannotSetItselfUpStopsTheRunWithItsReason) {
  CaseFunctionFactory broken = []() -> CaseFunction { throw std::runtime_error("no OpenGL here"); };
  auto outcome = run_supervised({item("good/a")}, broken, SupervisorOptions{});
  ASSERT_TRUE(std::holds_alternative<std::string>(outcome));
  EXPECT_THAT(std::get<std::string>(outcome), HasSubstr("no OpenGL here"));
}

TEST(SupervisedRun, WorkersAreReusedAcrossCases) {
  std::vector<WorkItem> items;
  for (int i = 0; i < 6; ++i) items.push_back(item("good/" + std::to_string(i)));
  SupervisorOptions options;
  options.jobs = 2;
  // Each case takes 20 ms, so that the second worker is ready before the first has run everything (trivial
  // cases on a loaded machine let one worker take all twelve, and the test failed without a fault).
  CaseFunctionFactory slow_cases = [] {
    CaseFunction run_case = misbehaving_cases()();
    return [run_case](const WorkItem& work, const CaseConfiguration& configuration) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return run_case(work, configuration);
    };
  };
  auto results = std::get<std::vector<CaseResult>>(run_supervised(items, slow_cases, options));
  std::set<std::string> processes;
  for (const CaseResult& result : results) processes.insert(result.message);
  // At most two workers for all the cases: one GL context each, not one per case. Work is handed out as workers
  // ask for it, so a worker that is ready first may take every case before the other starts: one is fine too.
  EXPECT_GE(processes.size(), 1u);
  EXPECT_LE(processes.size(), 2u);
  EXPECT_LT(processes.size(), results.size());
}

// A corpus run with an unexpected failure that passes when rerun is a flake; one that fails again is an
// unexpected failure; a baseline entry makes a failure expected; an expected failure that passes is an
// unexpected pass.
TEST(CorpusRun, RerunsTellFlakesFromFailuresAndTheBaselineDecidesTheRest) {
  std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("corpus_run_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  for (const char* id : {"t/always_fails", "t/flaky", "t/known_failure", "t/fixed", "t/fine"}) {
    std::filesystem::create_directories(root / "t");
    std::ofstream(root / (std::string(id) + ".shader_test")) << "not read by this case function\n";
  }
  std::filesystem::path flaky_marker = root / "flaky_ran_once";
  CorpusRunOptions options;
  options.corpus = root.string();
  options.precisions = {Precision::fp16};
  options.jobs = 2;
  auto parsed = parse_baseline("baseline.txt", "fail */fp16 t/known_.*\nfail gl12/* t/fixed\n");
  ASSERT_TRUE(std::holds_alternative<Baseline>(parsed));
  options.baseline = std::get<Baseline>(parsed);
  options.case_function = [flaky_marker] {
    return [flaky_marker](const WorkItem& work, const CaseConfiguration& configuration) {
      const Precision precision = configuration.precision;
      CaseResult result;
      result.test_id = work.id;
      result.precision = precision;
      result.status = CaseStatus::pass;
      if (work.id == "t/always_fails" || work.id == "t/known_failure") result.status = CaseStatus::fail;
      if (work.id == "t/flaky" && !std::filesystem::exists(flaky_marker)) {  // fails only the first time
        std::ofstream(flaky_marker) << "1";
        result.status = CaseStatus::fail;
      }
      return result;
    };
  };
  auto outcome = run_corpus(options);
  ASSERT_TRUE(std::holds_alternative<std::vector<CaseResult>>(outcome)) << std::get<std::string>(outcome);
  const auto& results = std::get<std::vector<CaseResult>>(outcome);
  ASSERT_EQ(results.size(), 5u);
  EXPECT_EQ(find(results, "t/always_fails", Precision::fp16).outcome, CaseOutcome::unexpected_failure);
  const CaseResult& flaky = find(results, "t/flaky", Precision::fp16);
  EXPECT_EQ(flaky.outcome, CaseOutcome::flake);
  EXPECT_EQ(flaky.first_status, CaseStatus::fail);
  EXPECT_EQ(flaky.status, CaseStatus::pass);
  EXPECT_EQ(find(results, "t/known_failure", Precision::fp16).outcome, CaseOutcome::expected_failure);
  EXPECT_EQ(find(results, "t/fixed", Precision::fp16).outcome, CaseOutcome::unexpected_pass);
  EXPECT_EQ(find(results, "t/fine", Precision::fp16).outcome, CaseOutcome::as_expected);
  // The summary counts them, and a JSON round trip keeps outcome and first status.
  EXPECT_THAT(
      summary_table(results),
      HasSubstr("5 cases: 2 unexpected (1 failures, 1 passes the baseline expected to fail), 1 flaky (0 known), "
                "1 expected failures"));
  CaseResult back = case_from_json(case_json(flaky));
  EXPECT_EQ(back.outcome, CaseOutcome::flake);
  EXPECT_EQ(back.first_status, CaseStatus::fail);
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace mpshade::conformance
