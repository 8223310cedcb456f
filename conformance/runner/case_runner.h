// Runs conformance cases: one test file at one precision, rendered by the multipass compiler on GL, by the
// pass simulator (exact and emulating the precision) and by the fp64 reference, judged by case_evaluation.h. One runner
// per process owns the process's one OSMesa context and reuses it (and the reference image of a test, which does not
// depend on the precision) across cases. Both the GoogleTest runner and `mpshade conform` run cases through this class.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "conformance/runner/case_evaluation.h"
#include "core/gl/gbuffer.h"
#include "core/gl/offscreen_context.h"
#include "core/scene/texture.h"
#include "core/testfile/test_file.h"
#include "refrender/interpreter.h"
#include "refrender/pass_simulator.h"

namespace mpshade::conformance {

// How a case's status compares with the run's baseline and its rerun (conformance/runner/baseline.h). Only
// the two `unexpected` outcomes fail a run.
enum class CaseOutcome {
  as_expected,         // a good status, and no baseline rule expects otherwise
  expected_failure,    // a bad status that a baseline rule names
  known_flake,         // a bad status, on a case a baseline rule calls a flake
  flake,               // a bad status that passed when rerun once: reported, not counted as a pass
  unexpected_failure,  // a bad status, not in the baseline, and bad again when rerun
  unexpected_pass,     // a good status where the baseline expects a failure: update the baseline
};
std::string_view case_outcome_name(CaseOutcome outcome);  // "as-expected", "expected-failure", …
std::optional<CaseOutcome> parse_case_outcome(std::string_view name);
bool case_outcome_is_unexpected(CaseOutcome outcome);

struct CaseResult {
  std::string test_id;  // the test's path below the corpus root, without ".shader_test"
  Precision precision = Precision::fp32;
  std::string target = "gl12";  // the machine the compiler targeted
  CaseStatus status = CaseStatus::error;
  CaseOutcome outcome = CaseOutcome::as_expected;  // set by the corpus runner
  std::optional<CaseStatus> first_status;          // a flake's status in its first run
  std::string message;                             // the failure's explanation, or the render error's diagnostics
  std::optional<std::string> divergence;           // the declared reason, for expected divergences
  std::optional<CaseEvaluation> evaluation;        // absent when the case could not be rendered
  int pass_count = 0;                              // passes the compiler emitted
  long long pixels_filled = 0;                     // fragments written over all passes (occlusion queries)
  double reference_milliseconds = 0;               // 0 when the reference came from the cache
  double render_milliseconds = 0;                  // compile + one cold frame, wall clock (not a frame time)
  double gpu_milliseconds = 0;                     // GL_TIME_ELAPSED over the passes of that one cold frame
  double metrics_milliseconds = 0;
  double simulator_milliseconds = 0;   // both simulations (and the simulator's G-buffer when not cached)
  std::vector<std::string> artifacts;  // images written for a failure
  std::string reproduce;               // commands that reproduce the case from a shell
};

// Test-only fault injection (conformance/unit/runner/fault_injection_test.cpp): each hook changes what one
// oracle sees, so that a test can check that the fault lands in its own bucket. The product (core/) has none.
struct FaultInjection {
  // Applied to every compiled program before GL and the simulator run it: a wrong rule of the compiler.
  std::function<void(pass::PassProgram&)> compiled;
  // Applied to the programs GL runs only (the simulator runs them unchanged): a wrong executor state.
  std::function<void(pass::PassProgram&)> executor_only;
  // Judge (c) with this precision's expectation: the precision the test asks for changed under the case.
  std::optional<Precision> expectation_precision;
};

class CaseRunner {
 public:
  // Creates the OSMesa context (throws gl::GlError when OSMesa cannot provide one). Failure images are
  // written below `artifact_directory` (none when it is empty).
  explicit CaseRunner(std::string artifact_directory = "");
  ~CaseRunner();
  CaseRunner(const CaseRunner&) = delete;
  CaseRunner& operator=(const CaseRunner&) = delete;

  CaseResult run(const testfile::TestFile& test, const std::string& test_id, Precision precision);

  // Tests only: every later run() applies these faults.
  void inject_faults(FaultInjection faults) { faults_ = std::move(faults); }

 private:
  struct CachedReference {
    std::optional<image::Image> image;
    reference::Rendering fp64;           // the reference's own fp64 values (compiler oracle)
    std::optional<gl::GBuffer> gbuffer;  // the first object alone, every attribute: the simulator's input
    std::string messages;                // the render error, when image is absent
    double milliseconds = 0;
  };
  CachedReference& reference_for(const testfile::TestFile& test);
  struct SimulatedPair {
    reference::SimulatedImage exact, emulated;
  };
  SimulatedPair simulate_both(const scene::Scene& scene, const std::vector<pass::ObjectProgram>& programs,
                              Precision precision, CachedReference& cached);
  void write_artifacts(CaseResult& result, const image::Image& reference, const image::Image& test,
                       const CaseEvaluation& evaluation, const std::vector<std::pair<std::string, image::Image>>& more);

  gl::OffscreenContext context_;
  std::unique_ptr<metrics::FlipEvaluator> flip_;
  std::string artifact_directory_;
  std::map<std::string, CachedReference> references_;
  FaultInjection faults_;  // by test path; the last few tests only
};

// A simulated picture (bottom row first, fp64) as an image (top row first, binary32), for failure images.
image::Image picture_image(const reference::SimulatedImage& simulated);

// The built-in textures only: conformance tests read no texture files (corpus/README.md).
scene::TextureResolver builtin_textures_only();

}  // namespace mpshade::conformance
