// Render the reference (cached per test) and the multipass image, evaluate, write failure images.
#include "conformance/runner/case_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "conformance/metrics/heatmap.h"
#include "core/image/exr_file.h"
#include "core/image/image_io.h"
#include "core/pass/pass_text.h"
#include "core/render/multipass_render.h"
#include "core/support/quantiles.h"
#include "core/support/user_error.h"
#include "refrender/reference_render.h"

namespace mpshade::conformance {

namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::string reproduce_commands(const std::string& path, const CaseConfiguration& configuration) {
  std::string p(precision_name(configuration.precision));
  std::string compiler;
  if (configuration.lut_size != 0) compiler += " --lut-size " + std::to_string(configuration.lut_size);
  if (configuration.cost_model != select::CostModel::passes)
    compiler += " --cost-model " + std::string(select::cost_model_name(configuration.cost_model));
  return "mpshade ref " + path + " -o ref.exr && mpshade render " + path + " --precision " + p + compiler + " -o " + p +
         ".exr && mpshade diff ref.exr " + p + ".exr --heatmap flip.png";
}

// The program every surface shader of the test compiles to, as pass text: two configurations whose texts are
// equal render the same image at the same cost. Empty when the test does not compile (it is then rendered, so
// that the failure is reported as the render reports it).
std::string compiled_program_text(const testfile::TestFile& test, const render::MultipassSettings& settings) {
  auto compiled = render::compile_request(testfile::scene_request(test), settings);
  const auto* request = std::get_if<render::CompiledRequest>(&compiled);
  if (!request) return "";
  std::string text;
  for (const render::CompiledShader& shader : request->shaders)
    text += pass::format_pass_program(shader.selection.program) + "\n----\n";
  return text;
}

ExtraMetrics extra_metrics(const image::Image& reference, const image::Image& test, Precision precision,
                           const CaseEvaluation& evaluation) {
  ExtraMetrics extra;
  for (double value : evaluation.flip_map.values)
    if (std::isfinite(value)) extra.flip_max = std::max(extra.flip_max, value);
  extra.psnr = evaluation.psnr;
  if (precision != Precision::rgba8) {
    metrics::UlpMetrics ulp = metrics::ulp_metrics(
        reference, test,
        precision == Precision::fp16 ? metrics::FloatFormat::binary16 : metrics::FloatFormat::binary32);
    extra.ulp_max = ulp.max;
    extra.ulp_mean = ulp.mean;
  }
  return extra;
}

WarmTiming warm_timing(const std::vector<gl::FrameStatistics>& frames) {
  std::vector<double> wall, gpu;
  for (const gl::FrameStatistics& frame : frames) {
    wall.push_back(frame.wall_milliseconds);
    gpu.push_back(frame.gpu_milliseconds);
  }
  Quantiles wall_quantiles = quantiles_of(wall);
  WarmTiming timing;
  timing.frames = static_cast<int>(frames.size());
  timing.wall_median = wall_quantiles.median;
  timing.wall_min = wall_quantiles.min;
  timing.wall_max = wall_quantiles.max;
  timing.gpu_median = quantiles_of(gpu).median;
  return timing;
}

}  // namespace

std::string configuration_label(const CaseConfiguration& configuration) {
  int lut_size =
      configuration.lut_size != 0 ? configuration.lut_size : select::default_lut_size(configuration.precision);
  return std::string(precision_name(configuration.precision)) + " lut " + std::to_string(lut_size) + " " +
         std::string(select::cost_model_name(configuration.cost_model));
}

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

CaseRunner::CaseRunner(CaseRunnerOptions options)
    : flip_(std::make_unique<metrics::FlipEvaluator>()), options_(std::move(options)) {}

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

CaseResult CaseRunner::run(const testfile::TestFile& test, const std::string& test_id,
                           const CaseConfiguration& configuration) {
  const Precision precision = configuration.precision;
  CaseResult result;
  result.test_id = test_id;
  result.precision = precision;
  result.lut_size = configuration.lut_size != 0 ? configuration.lut_size : select::default_lut_size(precision);
  result.cost_model = configuration.cost_model;
  result.reproduce = reproduce_commands(test.path, configuration);
  render::MultipassSettings settings;
  settings.precision = precision;
  settings.lut_size = configuration.lut_size;
  settings.cost_model = configuration.cost_model;
  settings.timed_frames = options_.warm_frames;

  // Folding: a configuration that compiles to a program already run for this test and precision is that run.
  std::string program;
  if (options_.fold_identical_programs) {
    if (folding_test_ != test.path) folding_test_ = test.path, programs_run_.clear();
    program = std::string(precision_name(precision)) + "\n" + compiled_program_text(test, settings);
    for (const auto& [earlier_program, earlier] : programs_run_) {
      if (earlier_program != program) continue;
      CaseResult folded = earlier;
      folded.lut_size = result.lut_size;
      folded.cost_model = result.cost_model;
      folded.reproduce = result.reproduce;
      folded.folded_into =
          earlier.folded_into.empty() ? configuration_label(earlier.configuration()) : earlier.folded_into;
      folded.reference_milliseconds = folded.render_milliseconds = folded.metrics_milliseconds = 0;
      folded.artifacts.clear();
      return folded;
    }
  }
  result = run_unfolded(test, settings, std::move(result));
  if (options_.fold_identical_programs && program.size() > std::string(precision_name(precision)).size() + 1)
    programs_run_.emplace_back(std::move(program), result);
  return result;
}

CaseResult CaseRunner::run_unfolded(const testfile::TestFile& test, const render::MultipassSettings& settings,
                                    CaseResult result) {
  const Precision precision = settings.precision;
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
  result.texture_bytes = rendering.statistics.texture_bytes;
  const long long bytes_per_channel = precision == Precision::rgba8 ? 1 : precision == Precision::fp16 ? 2 : 4;
  result.framebuffer_bytes =
      static_cast<long long>(rendering.image.width()) * rendering.image.height() * 4 * bytes_per_channel;
  if (!rendering.timed_frames.empty()) result.warm = warm_timing(rendering.timed_frames);

  start = std::chrono::steady_clock::now();
  CaseEvaluation evaluation = evaluate_case(*reference.image, rendering.image, precision, expectation, *flip_);
  result.extra = extra_metrics(*reference.image, rendering.image, precision, evaluation);
  result.metrics_milliseconds = milliseconds_since(start);
  result.status = evaluation.status;
  result.message = evaluation.explanation;
  if (evaluation.status == CaseStatus::fail) write_artifacts(result, *reference.image, rendering.image, evaluation);
  if (!options_.image_directory.empty()) write_gallery_images(result, *reference.image, rendering.image, evaluation);
  result.evaluation = std::move(evaluation);
  return result;
}

void CaseRunner::write_artifacts(CaseResult& result, const image::Image& reference, const image::Image& test,
                                 const CaseEvaluation& evaluation) {
  if (options_.artifact_directory.empty()) return;
  std::string folder_name = result.test_id + "." + std::string(precision_name(result.precision));
  std::filesystem::path folder = std::filesystem::path(options_.artifact_directory) / folder_name;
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

// The folder of a case's gallery images: TEST_ID with '/' as '.', then the configuration ("lighting.x.fp16-256-time").
std::string gallery_folder_name(const CaseResult& result) {
  std::string name = result.test_id;
  std::replace(name.begin(), name.end(), '/', '.');
  return name + "." + std::string(precision_name(result.precision)) + "-" + std::to_string(result.lut_size) + "-" +
         std::string(select::cost_model_name(result.cost_model));
}

void CaseRunner::write_gallery_images(CaseResult& result, const image::Image& reference, const image::Image& test,
                                      const CaseEvaluation& evaluation) {
  std::filesystem::path folder = std::filesystem::path(options_.image_directory) / gallery_folder_name(result);
  try {
    std::error_code unmade;
    std::filesystem::create_directories(folder, unmade);
    if (unmade) throw UserError("cannot create the folder: " + unmade.message());
    // write_png applies the OCIO display transform; the heatmap is scene-linear magma, so it shows as magma.
    image::write_png(reference, folder / "reference.png");
    image::write_png(test, folder / "result.png");
    image::write_png(metrics::heatmap_image(evaluation.flip_map), folder / "flip_heatmap.png");
    for (const char* name : {"reference.png", "result.png", "flip_heatmap.png"})
      result.artifacts.push_back((folder / name).string());
  } catch (const UserError& failure) {
    result.message += "(could not write the gallery images into " + folder.string() + ": " + failure.what() + ")\n";
  }
}

}  // namespace mpshade::conformance
