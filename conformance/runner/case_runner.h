// Runs conformance cases: one test file at one precision, rendered by the multipass compiler on GL and by
// the fp64 reference, judged by case_evaluation.h. One runner per process owns the process's one OSMesa
// context and reuses it (and the reference image of a test, which does not depend on the precision)
// across cases. Both the GoogleTest runner and `mpshade conform` run cases through this class.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "conformance/runner/case_evaluation.h"
#include "core/gl/offscreen_context.h"
#include "core/scene/texture.h"
#include "core/testfile/test_file.h"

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
  std::vector<std::string> artifacts;  // images written for a failure
  std::string reproduce;               // commands that reproduce the case from a shell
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

 private:
  struct CachedReference {
    std::optional<image::Image> image;
    std::string messages;  // the render error, when image is absent
    double milliseconds = 0;
  };
  const CachedReference& reference_for(const testfile::TestFile& test);
  void write_artifacts(CaseResult& result, const image::Image& reference, const image::Image& test,
                       const CaseEvaluation& evaluation);

  gl::OffscreenContext context_;
  std::unique_ptr<metrics::FlipEvaluator> flip_;
  std::string artifact_directory_;
  std::map<std::string, CachedReference> references_;  // by test path; the last few tests only
};

// The built-in textures only: conformance tests read no texture files (corpus/README.md).
scene::TextureResolver builtin_textures_only();

}  // namespace mpshade::conformance
