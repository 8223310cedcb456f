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
#include <variant>
#include <vector>

#include "conformance/runner/case_evaluation.h"
#include "core/gl/gbuffer.h"
#include "core/gl/offscreen_context.h"
#include "core/render/multipass_render.h"
#include "core/scene/texture.h"
#include "core/select/gl12.h"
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

// What a case compiles and runs with beyond the test itself: the framebuffer precision, and the compiler's
// isl+ table size and cost model (the axes of `mpshade sweep`). A precision alone is the default configuration
// (what `mpshade conform` runs).
struct CaseConfiguration {
  Precision precision = Precision::fp32;
  int lut_size = 0;  // entries of isl+ math tables; 0: select::default_lut_size(precision)
  select::CostModel cost_model = select::CostModel::passes;
  std::string target{select::default_target_name};  // what the shaders compile for (select/target.h)

  CaseConfiguration() = default;
  CaseConfiguration(Precision precision_alone) : precision(precision_alone) {}  // NOLINT(google-explicit-constructor)
  CaseConfiguration(Precision precision_, int lut_size_, select::CostModel cost_model_,
                    std::string target_ = std::string(select::default_target_name))
      : precision(precision_), lut_size(lut_size_), cost_model(cost_model_), target(std::move(target_)) {}
  bool operator==(const CaseConfiguration&) const = default;
};
// "fp16 lut 256 passes": the table size as used (the precision's default when lut_size is 0).
std::string configuration_label(const CaseConfiguration& configuration);

// Warm-frame timing of a case (CaseRunnerOptions::warm_frames frames after the cold one): wall and GPU
// milliseconds of each frame, median, min and max.
struct WarmTiming {
  int frames = 0;
  double wall_median = 0, wall_min = 0, wall_max = 0;
  double gpu_median = 0;
};

// Metrics the verdict does not use but a sweep reports (computed for every rendered case).
struct ExtraMetrics {
  double flip_max = 0;               // the largest per-pixel LDR-FLIP
  double psnr = 0;                   // dB with peak 1 (metrics::numeric_metrics); +inf for identical images
  double ulp_max = 0, ulp_mean = 0;  // in the precision's IEEE format (binary16 / binary32); 0 at rgba8
};

struct CaseResult {
  std::string test_id;  // the test's path below the corpus root, without ".shader_test"
  Precision precision = Precision::fp32;
  int lut_size = 0;  // the isl+ table size the case compiled with (the precision's default resolved)
  select::CostModel cost_model = select::CostModel::passes;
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
  long long texture_bytes = 0;         // texture variables, lookup tables and copy scratch of one frame
  long long framebuffer_bytes = 0;     // the colour framebuffer: width · height · 4 channels at the precision
  std::optional<ExtraMetrics> extra;   // absent when the case could not be rendered
  std::optional<WarmTiming> warm;      // when the runner times warm frames
  // The label of an earlier configuration of the same test and precision whose compiled program is identical
  // (a table size for a program without tables, a cost model that chose the same passes): the case was not
  // rendered again, its figures are that configuration's. Empty for a case that ran.
  std::string folded_into;

  CaseConfiguration configuration() const { return {precision, lut_size, cost_model, target}; }
};

struct CaseRunnerOptions {
  std::string artifact_directory;  // failure images are written below it (none when empty)
  int warm_frames = 0;             // warm frames timed after the cold one (0: the cold frame only)
  // Compile each configuration first and fold it into an earlier configuration of the same test and precision
  // whose program is the same (CaseResult::folded_into), instead of rendering it again.
  bool fold_identical_programs = false;
  // Write reference.png, result.png and flip_heatmap.png (through the OCIO display transform) of every case
  // below this folder, in TEST_ID.CONFIGURATION folders (none when empty): the sweep report's gallery.
  std::string image_directory;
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
  // Sees the GL image of every case rendered (the mutation-score harness, conformance/mutation, compares it with
  // the unmutated run's to tell an equivalent mutant from one that changes the output).
  std::function<void(const image::Image& gl_image)> observe_gl_image;
};

// What render::compile_request gives: the compiled request or the failure to report.
using CompileOutcome = std::variant<render::CompiledRequest, render::RenderFailure>;

class CaseRunner {
 public:
  // Creates the OSMesa context (throws gl::GlError when OSMesa cannot provide one).
  explicit CaseRunner(CaseRunnerOptions options = {});
  ~CaseRunner();
  CaseRunner(const CaseRunner&) = delete;
  CaseRunner& operator=(const CaseRunner&) = delete;

  CaseResult run(const testfile::TestFile& test, const std::string& test_id, const CaseConfiguration& configuration);

  // Tests (and the mutation harness) only: every later run() applies these faults.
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
  // Renders and evaluates one configuration; `compiled_already`, when given, is the test's compile under `settings`.
  CaseResult run_unfolded(const testfile::TestFile& test, const render::MultipassSettings& settings, CaseResult result,
                          std::optional<CompileOutcome> compiled_already = std::nullopt);
  struct SimulatedPair {
    reference::SimulatedImage exact, emulated;
  };
  SimulatedPair simulate_both(const scene::Scene& scene, const std::vector<pass::ObjectProgram>& programs,
                              Precision precision, CachedReference& cached);
  void write_artifacts(CaseResult& result, const image::Image& reference, const image::Image& test,
                       const CaseEvaluation& evaluation, const std::vector<std::pair<std::string, image::Image>>& more);
  void write_gallery_images(CaseResult& result, const image::Image& reference, const image::Image& test,
                            const CaseEvaluation& evaluation);

  gl::OffscreenContext context_;
  std::unique_ptr<metrics::FlipEvaluator> flip_;
  CaseRunnerOptions options_;
  std::map<std::string, CachedReference> references_;  // by test path; the last few tests only
  FaultInjection faults_;
  // For folding: the current test's compiled programs (as pass text, with the precision) and their results.
  std::string folding_test_;
  std::vector<std::pair<std::string, CaseResult>> programs_run_;
};

// A simulated picture (bottom row first, fp64) as an image (top row first, binary32), for failure images.
image::Image picture_image(const reference::SimulatedImage& simulated);

// The folder below CaseRunnerOptions::image_directory that holds a case's gallery images.
std::string gallery_folder_name(const CaseResult& result);

// The built-in textures only: conformance tests read no texture files (corpus/README.md).
scene::TextureResolver builtin_textures_only();

}  // namespace mpshade::conformance
