// The mutation-score harness (conformance/mutation) on a few mutants of one corpus test: it kills a mutant it must
// kill, through the oracle that mutant's site must reach, and classifies a mutant GL cannot see as equivalent.
#include <gtest/gtest.h>

#include "conformance/mutation/mutation_run.h"

namespace mpshade::conformance::mutation {
namespace {

// smoke/diffuse_sphere: FB = diffuse(); FB *= color(0.5, 0.7, 0.9, 1) — a diffuse draw, then a blend with source
// factor dst_colour and destination factor zero (dst · src). Its bounds are max-abs 0.012, 0.002 and 1e-4.
MutationReport run_on_diffuse_sphere(const std::string& mutants) {
  MutationRunOptions options;
  options.corpus = "corpus";
  options.filter = "^smoke/diffuse_sphere/";
  options.mutant_filter = mutants;
  options.jobs = 2;
  auto outcome = run_mutation(options);
  if (const auto* failure = std::get_if<std::string>(&outcome)) ADD_FAILURE() << *failure;
  return std::get<MutationReport>(std::move(outcome));
}

const MutantResult& only(const MutationReport& report) {
  EXPECT_EQ(report.mutants.size(), 1u);
  return report.mutants.at(0);
}

bool killed_by(const MutantResult& mutant, Precision precision, Oracle oracle) {
  for (const auto& [where, cell] : mutant.cells)
    if (where.first == precision && cell.kill)
      for (Oracle failed : cell.kill->disagreeing)
        if (failed == oracle) return true;
  return false;
}

// Killed at every precision, with `killer` among the oracles that failed and `spared` not.
void expect_killed_by(const MutantResult& mutant, Oracle killer, Oracle spared) {
  for (Precision precision : all_precisions) {
    SCOPED_TRACE(precision_name(precision));
    EXPECT_TRUE(mutant.changed_at(precision));
    EXPECT_TRUE(mutant.killed_at(precision));
    EXPECT_TRUE(killed_by(mutant, precision, killer));
    EXPECT_FALSE(killed_by(mutant, precision, spared));
  }
}

// The blend's source factor dst_colour → one in the pass the rule emits: the pass draws the constant
// (0.5, 0.7, 0.9) instead of multiplying by it, so where the sphere is unlit (diffuse 0, reference 0) the image is
// 0.9 in blue, far above every bound. The simulator runs the same mutated pass, so the compiler oracle (a) sees
// |simulated − reference| ≈ 0.9 against its 1e-9 bound, and the executor oracle (b) sees GL agree with it.
TEST(MutationHarness, KillsAWrongBlendFactorOfARuleThroughTheCompilerOracle) {
  const MutationReport report = run_on_diffuse_sphere(
      "^emitted pass · fb: Multiply\\(fb, geom\\) — blend dst·src · geometry · blend\\.source "
      "dst_colour → one$");
  expect_killed_by(only(report), Oracle::compiler, Oracle::executor);
  EXPECT_DOUBLE_EQ(lowest_score(report), 1.0);
}

// The same factor changed in what the executor hands glBlendFunc: GL draws the constant, the simulator still
// multiplies, so (b) sees a difference of up to 0.9 (230 rgba8 units, far more fp16/fp32 ulps) and (a) nothing.
TEST(MutationHarness, KillsAWrongGlBlendFactorThroughTheExecutorOracle) {
  const MutationReport report = run_on_diffuse_sphere("^executor state · glBlendFunc\\(sfactor\\) dst_colour → one$");
  expect_killed_by(only(report), Oracle::executor, Oracle::compiler);
}

// Depth writes switched on where the executor draws with depth test EQUAL and writes off: a fragment passes only
// where its depth equals the stored one (the pre-pass drew the same mesh with an invariant position), so writing it
// stores the value already there; colour is unchanged and the image must be identical: equivalent, not a survivor.
TEST(MutationHarness, ClassifiesAMutantGlCannotSeeAsEquivalent) {
  const MutationReport report = run_on_diffuse_sphere("^executor state · glDepthMask\\(flag\\) off → on$");
  const MutantResult& mutant = only(report);
  for (Precision precision : all_precisions) {
    SCOPED_TRACE(precision_name(precision));
    EXPECT_TRUE(mutant.exercised_at(precision));
    EXPECT_FALSE(mutant.changed_at(precision));
    EXPECT_FALSE(mutant.killed_at(precision));
  }
  const std::string table = kill_table_markdown(report);
  EXPECT_NE(table.find("equivalent (no image changed, nothing failed): 1."), std::string::npos) << table;
}

// A point's key reads back as the same point, and a mutant's alternatives are the other values of its field.
TEST(MutationHarness, PointKeysReadBackAndAlternativesAreTheOtherValues) {
  const Point relation{Site::emitted_pass, "control flow", "relation", Field::alpha_reference, 0.5};
  ASSERT_TRUE(parse_point(relation.key()).has_value());
  EXPECT_EQ(*parse_point(relation.key()), relation);
  EXPECT_EQ(alternatives(relation), (std::vector<double>{0.25, 0.75}));
  const Point comparison{Site::executor_state, "", "", Field::depth_comparison, 3};  // equal
  EXPECT_EQ(alternatives(comparison), (std::vector<double>{0, 1, 2, 4, 5, 6, 7}));   // the 7 other comparisons
  EXPECT_FALSE(parse_point("emitted pass|r|k|no such field|0").has_value());
}

}  // namespace
}  // namespace mpshade::conformance::mutation
