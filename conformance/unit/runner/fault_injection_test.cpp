// Each oracle catches its own kind of fault, and only that one: through the runner's test-only hook
// (case_runner.h, FaultInjection) a wrong compiler rule, a wrong executor blend state and a changed precision
// are injected into the smoke test corpus/smoke/diffuse_sphere (two passes: the diffuse draw, then a blend
// dst·src multiplying by the constant (0.5, 0.7, 0.9, 1)), and each must land in its bucket.
//
// Why each fault lands where it does, argued from the buckets' definitions (case_evaluation.h):
// - a wrong rule (the multiply blend's destination factor zero → one, so FB = d·c + d): both GL and the
//   simulator run the wrong program, so they agree ((b) holds) while the exact simulation leaves the
//   reference by d·1 ≈ up to 1 at lit pixels, far over (a)'s 1e-9 bound (no tables); (c) fails too (GL is
//   just as wrong) — the verdict blames the compiler first.
// - the same change given to GL alone: the simulator runs the right program, so (a) holds, and GL leaves
//   the emulation by up to d (hundreds of format units): (b) fails.
// - judging an rgba8 run with the fp32 expectation (max-abs 1e-4): the programs are right, so (a) and
//   (b) hold, and rgba8's rounding (up to 0.5/255 ≈ 0.002 per store) exceeds 1e-4: (c) fails alone.
#include <gtest/gtest.h>

#include "conformance/runner/case_runner.h"

namespace mpshade::conformance {
namespace {

const char* const smoke_test = "corpus/smoke/diffuse_sphere.shader_test";

testfile::TestFile read_smoke_test() {
  auto read = testfile::read_test_file(smoke_test);
  EXPECT_TRUE(std::holds_alternative<testfile::TestFile>(read));
  return std::get<testfile::TestFile>(read);
}

// The multiply blend's destination factor zero becomes one.
void break_the_multiply_blend(pass::PassProgram& program) {
  int changed = 0;
  for (pass::Pass& p : program.passes)
    if (auto* geom = std::get_if<pass::GeomPass>(&p))
      if (geom->state.blend.enabled && geom->state.blend.destination == pass::BlendFactor::zero) {
        geom->state.blend.destination = pass::BlendFactor::one;
        ++changed;
      }
  ASSERT_EQ(changed, 1) << "the smoke test's program has one multiply blend";
}

bool blames(const CaseResult& result, Oracle oracle) {
  const auto& disagreeing = result.evaluation->disagreeing;
  return std::find(disagreeing.begin(), disagreeing.end(), oracle) != disagreeing.end();
}

TEST(FaultInjection, WithoutFaultsEveryOracleAgrees) {
  CaseRunner runner;
  CaseResult result = runner.run(read_smoke_test(), "smoke/diffuse_sphere", Precision::fp32);
  ASSERT_TRUE(result.evaluation) << result.message;
  EXPECT_EQ(result.status, CaseStatus::pass) << result.message;
  EXPECT_TRUE(result.evaluation->disagreeing.empty());
  EXPECT_TRUE(result.evaluation->compiler->holds());
  EXPECT_TRUE(result.evaluation->executor->holds());
}

TEST(FaultInjection, AWrongRuleLandsInTheCompilerBucket) {
  CaseRunner runner;
  runner.inject_faults({break_the_multiply_blend, {}, std::nullopt, {}});
  CaseResult result = runner.run(read_smoke_test(), "smoke/diffuse_sphere", Precision::fp32);
  ASSERT_TRUE(result.evaluation) << result.message;
  EXPECT_EQ(result.status, CaseStatus::fail);
  EXPECT_GT(result.evaluation->compiler->error, 0.1);
  EXPECT_TRUE(result.evaluation->executor->holds()) << result.message;
  EXPECT_EQ(result.evaluation->disagreeing.front(), Oracle::compiler);
  EXPECT_NE(result.message.find("compiler oracle"), std::string::npos) << result.message;
}

TEST(FaultInjection, AWrongExecutorBlendStateLandsInTheExecutorBucket) {
  CaseRunner runner;
  runner.inject_faults({{}, break_the_multiply_blend, std::nullopt, {}});
  CaseResult result = runner.run(read_smoke_test(), "smoke/diffuse_sphere", Precision::fp16);
  ASSERT_TRUE(result.evaluation) << result.message;
  EXPECT_EQ(result.status, CaseStatus::fail);
  EXPECT_TRUE(result.evaluation->compiler->holds()) << result.message;
  EXPECT_GT(result.evaluation->executor->error, 100);
  EXPECT_TRUE(blames(result, Oracle::executor));
  EXPECT_FALSE(blames(result, Oracle::compiler));
  EXPECT_NE(result.message.find("executor oracle"), std::string::npos) << result.message;
}

TEST(FaultInjection, APrecisionChangeLandsInThePrecisionBucketAlone) {
  CaseRunner runner;
  runner.inject_faults({{}, {}, Precision::fp32, {}});
  CaseResult result = runner.run(read_smoke_test(), "smoke/diffuse_sphere", Precision::rgba8);
  ASSERT_TRUE(result.evaluation) << result.message;
  EXPECT_EQ(result.status, CaseStatus::fail);
  EXPECT_EQ(result.evaluation->disagreeing, std::vector<Oracle>{Oracle::precision}) << result.message;
  EXPECT_GT(result.evaluation->metrics.at(testfile::Metric::max_abs), 1e-4);
}

}  // namespace
}  // namespace mpshade::conformance
