// Render the reference (cached per test) and the multipass image, evaluate, write failure images.
#include "conformance/runner/case_runner.h"

#include <chrono>
#include <filesystem>

#include "conformance/metrics/heatmap.h"
#include "core/image/exr_file.h"
#include "core/render/multipass_render.h"
#include "core/support/user_error.h"
#include "refrender/reference_render.h"

namespace mpshade::conformance {

namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::string reproduce_commands(const std::string& path, Precision precision) {
  std::string p(precision_name(precision));
  return "mpshade ref " + path + " -o ref.exr && mpshade render " + path + " --precision " + p + " -o " + p +
         ".exr && mpshade diff ref.exr " + p + ".exr --heatmap flip.png";
}

}  // namespace

std::string_view case_outcome_name(CaseOutcome outcome) {
  switch (outcome) {
    case CaseOutcome::as_expected: return "as-expected";
    case CaseOutcome::expected_failure: return "expected-failure";
    case CaseOutcome::known_flake: return "known-flake";
    case CaseOutcome::flake: return "flake";
    case CaseOutcome::unexpected_failure: return "unexpected-failure";
    case CaseOutcome::unexpected_pass: return "unexpected-pass";
  }
  return "?";
}

std::optional<CaseOutcome> parse_case_outcome(std::string_view name) {
  for (CaseOutcome outcome : {CaseOutcome::as_expected, CaseOutcome::expected_failure, CaseOutcome::known_flake,
                              CaseOutcome::flake, CaseOutcome::unexpected_failure, CaseOutcome::unexpected_pass})
    if (case_outcome_name(outcome) == name) return outcome;
  return std::nullopt;
}

bool case_outcome_is_unexpected(CaseOutcome outcome) {
  return outcome == CaseOutcome::unexpected_failure || outcome == CaseOutcome::unexpected_pass;
}

scene::TextureResolver builtin_textures_only() {
  return [](const std::string& name) { return scene::builtin_texture(name); };
}

CaseRunner::CaseRunner(std::string artifact_directory)
    : flip_(std::make_unique<metrics::FlipEvaluator>()), artifact_directory_(std::move(artifact_directory)) {}

CaseRunner::~CaseRunner() = default;

const CaseRunner::CachedReference& CaseRunner::reference_for(const testfile::TestFile& test) {
  auto found = references_.find(test.path);
  if (found != references_.end()) return found->second;
  if (references_.size() > 8) references_.clear();  // a corpus is run test by test: keep memory flat
  auto start = std::chrono::steady_clock::now();
  CachedReference cached;
  auto rendered = reference::render_reference(testfile::scene_request(test), {}, builtin_textures_only());
  if (const auto* failure = std::get_if<reference::ReferenceFailure>(&rendered)) {
    cached.messages = failure->messages;
  } else {
    cached.image = std::get<reference::ReferenceRendering>(rendered).rendering.to_image();
  }
  cached.milliseconds = milliseconds_since(start);
  return references_.emplace(test.path, std::move(cached)).first->second;
}

CaseResult CaseRunner::run(const testfile::TestFile& test, const std::string& test_id, Precision precision) {
  CaseResult result;
  result.test_id = test_id;
  result.precision = precision;
  result.reproduce = reproduce_commands(test.path, precision);
  const testfile::Expectation& expectation = test.expectation(precision);
  result.divergence = expectation.divergence;

  bool cached = references_.count(test.path) > 0;
  const CachedReference& reference = reference_for(test);
  result.reference_milliseconds = cached ? 0 : reference.milliseconds;
  if (!reference.image) {
    result.message = "the reference could not render the test:\n" + reference.messages;
    return result;
  }

  auto start = std::chrono::steady_clock::now();
  render::MultipassSettings settings;
  settings.precision = precision;
  auto rendered = render::render_multipass(testfile::scene_request(test), settings, builtin_textures_only());
  result.render_milliseconds = milliseconds_since(start);
  if (const auto* failure = std::get_if<render::RenderFailure>(&rendered)) {
    result.message = "the multipass compiler could not render the test:\n" + failure->messages;
    return result;
  }
  const render::MultipassRendering& rendering = std::get<render::MultipassRendering>(rendered);
  result.pass_count = rendering.pass_count;
  result.pixels_filled = rendering.statistics.pixels_touched;
  result.gpu_milliseconds = rendering.statistics.gpu_milliseconds;

  start = std::chrono::steady_clock::now();
  CaseEvaluation evaluation = evaluate_case(*reference.image, rendering.image, precision, expectation, *flip_);
  result.metrics_milliseconds = milliseconds_since(start);
  result.status = evaluation.status;
  result.message = evaluation.explanation;
  if (evaluation.status == CaseStatus::fail) write_artifacts(result, *reference.image, rendering.image, evaluation);
  result.evaluation = std::move(evaluation);
  return result;
}

void CaseRunner::write_artifacts(CaseResult& result, const image::Image& reference, const image::Image& test,
                                 const CaseEvaluation& evaluation) {
  if (artifact_directory_.empty()) return;
  std::string folder_name = result.test_id + "." + std::string(precision_name(result.precision));
  std::filesystem::path folder = std::filesystem::path(artifact_directory_) / folder_name;
  try {
    std::error_code unmade;
    std::filesystem::create_directories(folder, unmade);
    if (unmade) throw UserError("cannot create the folder: " + unmade.message());
    std::vector<std::pair<std::string, const image::Image*>> images = {{"reference.exr", &reference},
                                                                       {"result.exr", &test}};
    image::Image heatmap = metrics::heatmap_image(evaluation.flip_map);
    images.emplace_back("flip_heatmap.exr", &heatmap);
    for (const auto& [name, picture] : images) {
      image::write_exr(*picture, folder / name);
      result.artifacts.push_back((folder / name).string());
    }
  } catch (const UserError& failure) {
    result.message += "(could not write the failure images into " + folder.string() + ": " + failure.what() + ")\n";
  }
}

}  // namespace mpshade::conformance
