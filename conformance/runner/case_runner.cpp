// Render the reference (cached per test) and the multipass image, evaluate, write failure images.
#include "conformance/runner/case_runner.h"

#include <chrono>
#include <filesystem>

#include "conformance/metrics/heatmap.h"
#include "core/image/exr_file.h"
#include "core/image/image_io.h"
#include "core/render/multipass_render.h"
#include "core/support/quantiles.h"
#include "core/support/user_error.h"
#include "refrender/pass_simulator.h"
#include "refrender/reference_render.h"

namespace mpshade::conformance {

namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The simulator reads every attribute of the G-buffer (pass_simulator.h).
const gl::AttributeSet simulator_attributes{true, true, false, true, true};

}  // namespace

image::Image picture_image(const reference::SimulatedImage& simulated) {
  image::Image out(simulated.width, simulated.height);
  for (int y = 0; y < simulated.height; ++y)
    for (int x = 0; x < simulated.width; ++x) {
      const auto& p = simulated.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(simulated.width) +
                                       static_cast<std::size_t>(x)];
      out.at(x, simulated.height - 1 - y) = {static_cast<float>(p[0]), static_cast<float>(p[1]),
                                             static_cast<float>(p[2]), static_cast<float>(p[3])};
    }
  return out;
}

namespace {

std::string reproduce_commands(const std::string& path, const CaseConfiguration& configuration) {
  std::string p(precision_name(configuration.precision));
  std::string compiler;
  if (configuration.lut_size != 0) compiler += " --lut-size " + std::to_string(configuration.lut_size);
  if (configuration.cost_model != select::CostModel::passes)
    compiler += " --cost-model " + std::string(select::cost_model_name(configuration.cost_model));
  compiler += select::target_options_text(configuration.target);
  return "mpshade ref " + path + " -o ref.exr && mpshade render " + path + " --precision " + p + compiler + " -o " + p +
         ".exr && mpshade diff ref.exr " + p + ".exr --heatmap flip.png && mpshade triage " + path + " --precision " +
         p + compiler;
}

// The program every surface shader of the test compiled to, as pass text: two configurations whose texts are
// equal render the same image at the same cost. Empty when the test does not compile (it is then rendered, so
// that the failure is reported as the render reports it).
std::string compiled_program_text(const CompileOutcome& compiled) {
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

std::string configuration_label(const CaseConfiguration& configuration) {
  int lut_size =
      configuration.lut_size != 0 ? configuration.lut_size : select::default_lut_size(configuration.precision);
  std::string label = std::string(precision_name(configuration.precision)) + " lut " + std::to_string(lut_size) + " " +
                      std::string(select::cost_model_name(configuration.cost_model));
  if (configuration.target != select::default_target_name) label += " " + configuration.target;
  return label;
}

scene::TextureResolver builtin_textures_only() {
  return [](const std::string& name) { return scene::builtin_texture(name); };
}

CaseRunner::CaseRunner(CaseRunnerOptions options)
    : flip_(std::make_unique<metrics::FlipEvaluator>()), options_(std::move(options)) {}

CaseRunner::~CaseRunner() = default;

CaseRunner::CachedReference& CaseRunner::reference_for(const testfile::TestFile& test) {
  auto found = references_.find(test.path);
  if (found != references_.end()) return found->second;
  if (references_.size() > 8) references_.clear();  // a corpus is run test by test: keep memory flat
  auto start = std::chrono::steady_clock::now();
  CachedReference cached;
  auto rendered = reference::render_reference(testfile::scene_request(test), {}, builtin_textures_only());
  if (const auto* failure = std::get_if<reference::ReferenceFailure>(&rendered)) {
    cached.messages = failure->messages;
  } else {
    cached.fp64 = std::move(std::get<reference::ReferenceRendering>(rendered).rendering);
    cached.image = cached.fp64.to_image();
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
  result.target = configuration.target;
  result.reproduce = reproduce_commands(test.path, configuration);
  render::MultipassSettings settings;
  settings.target = configuration.target;
  settings.precision = precision;
  settings.lut_size = configuration.lut_size;
  settings.cost_model = configuration.cost_model;
  settings.timed_frames = options_.warm_frames;

  // Folding: a configuration that compiles to a program already run for this test and precision is that run.
  // The compile that folding needs is the one the render uses (run_unfolded), done once.
  std::string program;
  std::optional<CompileOutcome> compiled;
  double compile_milliseconds = 0;
  if (options_.fold_identical_programs) {
    if (folding_test_ != test.path) folding_test_ = test.path, programs_run_.clear();
    const auto start = std::chrono::steady_clock::now();
    compiled = render::compile_request(testfile::scene_request(test), settings);
    compile_milliseconds = milliseconds_since(start);
    program = std::string(precision_name(precision)) + "\n" + compiled_program_text(*compiled);
    for (const auto& [earlier_program, earlier] : programs_run_) {
      if (earlier_program != program) continue;
      CaseResult folded = earlier;
      folded.lut_size = result.lut_size;
      folded.cost_model = result.cost_model;
      folded.target = result.target;  // a program another target also compiles to is still this target's run
      folded.reproduce = result.reproduce;
      folded.folded_into =
          earlier.folded_into.empty() ? configuration_label(earlier.configuration()) : earlier.folded_into;
      folded.reference_milliseconds = folded.render_milliseconds = folded.metrics_milliseconds = 0;
      folded.artifacts.clear();
      return folded;
    }
  }
  result = run_unfolded(test, settings, std::move(result), std::move(compiled));
  result.render_milliseconds += compile_milliseconds;
  if (options_.fold_identical_programs && program.size() > std::string(precision_name(precision)).size() + 1)
    programs_run_.emplace_back(std::move(program), result);
  return result;
}

CaseResult CaseRunner::run_unfolded(const testfile::TestFile& test, const render::MultipassSettings& settings,
                                    CaseResult result, std::optional<CompileOutcome> compiled_already) {
  const Precision precision = settings.precision;
  const testfile::Expectation& expectation = test.expectation(precision);
  result.divergence = expectation.divergence;

  bool cached = references_.count(test.path) > 0;
  CachedReference& reference = reference_for(test);
  result.reference_milliseconds = cached ? 0 : reference.milliseconds;
  if (!reference.image) {
    result.message = "the reference could not render the test:\n" + reference.messages;
    return result;
  }

  auto start = std::chrono::steady_clock::now();
  CompileOutcome compiled_request = compiled_already ? std::move(*compiled_already)
                                                     : render::compile_request(testfile::scene_request(test), settings);
  if (const auto* failure = std::get_if<render::RenderFailure>(&compiled_request)) {
    result.render_milliseconds = milliseconds_since(start);
    result.message = "the multipass compiler could not render the test:\n" + failure->messages;
    return result;
  }
  const render::CompiledRequest& compiled = std::get<render::CompiledRequest>(compiled_request);
  std::vector<pass::ObjectProgram> programs = render::object_programs(compiled);
  std::vector<pass::ObjectProgram> gl_programs = programs;
  // Fault injection (tests only): the changed programs live in these copies.
  std::vector<pass::PassProgram> faulty(programs.size()), faulty_for_gl(programs.size());
  for (std::size_t i = 0; i < programs.size(); ++i) {
    if (faults_.compiled) {
      faulty[i] = *programs[i].program;
      faults_.compiled(faulty[i]);
      programs[i].program = gl_programs[i].program = &faulty[i];
    }
    if (faults_.executor_only) {
      faulty_for_gl[i] = *programs[i].program;
      faults_.executor_only(faulty_for_gl[i]);
      gl_programs[i].program = &faulty_for_gl[i];
    }
  }
  auto rendered = render::execute_programs(compiled.scene, gl_programs, settings, builtin_textures_only());
  result.render_milliseconds = milliseconds_since(start);
  if (const auto* failure = std::get_if<render::RenderFailure>(&rendered)) {
    result.message = "the multipass compiler could not render the test:\n" + compiled.messages + failure->messages;
    return result;
  }
  const render::MultipassRendering& rendering = std::get<render::MultipassRendering>(rendered);
  if (faults_.observe_gl_image) faults_.observe_gl_image(rendering.image);
  result.pass_count = rendering.pass_count;
  result.pixels_filled = rendering.statistics.pixels_touched;
  result.gpu_milliseconds = rendering.statistics.gpu_milliseconds;
  result.texture_bytes = rendering.statistics.texture_bytes;
  const long long bytes_per_channel = precision == Precision::rgba8 ? 1 : precision == Precision::fp16 ? 2 : 4;
  result.framebuffer_bytes =
      static_cast<long long>(rendering.image.width()) * rendering.image.height() * 4 * bytes_per_channel;
  if (!rendering.timed_frames.empty()) result.warm = warm_timing(rendering.timed_frames);

  // The second oracle: the same programs on the CPU, exact (against the reference) and emulating the
  // precision (against GL), from the first object's G-buffer (the executor draws the first object only).
  start = std::chrono::steady_clock::now();
  SimulatedPair simulated = simulate_both(compiled.scene, programs, precision, reference);
  result.simulator_milliseconds = milliseconds_since(start);

  start = std::chrono::steady_clock::now();
  const testfile::Expectation& judged =
      faults_.expectation_precision ? test.expectation(*faults_.expectation_precision) : expectation;
  CaseEvaluation evaluation = evaluate_case(*reference.image, rendering.image, precision, judged, *flip_);
  std::vector<const pass::PassProgram*> program_pointers;
  for (const pass::ObjectProgram& object : programs) program_pointers.push_back(object.program);
  const Fp64Picture reference_picture{reference.fp64.width, reference.fp64.height, &reference.fp64.pixels};
  const Fp64Picture exact{simulated.exact.width, simulated.exact.height, &simulated.exact.pixels};
  const Fp64Picture emulated{simulated.emulated.width, simulated.emulated.height, &simulated.emulated.pixels};
  add_oracle_checks(evaluation, compiler_check(reference_picture, exact, compiler_error_bound(program_pointers)),
                    executor_check(emulated, rendering.image, precision,
                                   executor_error_bound(program_pointers, result.pass_count, precision)),
                    judged);
  result.extra = extra_metrics(*reference.image, rendering.image, precision, evaluation);
  result.metrics_milliseconds = milliseconds_since(start);
  result.status = evaluation.status;
  result.message = evaluation.explanation;
  // [expect] passes: the compiled pass count on this target, exactly.
  const auto expected_passes = judged.passes.find(settings.target);
  if (expected_passes != judged.passes.end()) {
    const int passes = render::pass_count(compiled);
    if (passes != expected_passes->second) {
      result.status = CaseStatus::fail;
      result.message += test.path + ":" + std::to_string(judged.passes_line) + ": passes: target " + settings.target +
                        " at " + std::string(precision_name(precision)) + " takes " + std::to_string(passes) +
                        " passes, the test expects " + std::to_string(expected_passes->second) +
                        " (update the count if the change is intended)\n";
    }
  }
  if (evaluation.status == CaseStatus::fail)
    write_artifacts(result, *reference.image, rendering.image, evaluation,
                    {{"simulator_exact.exr", picture_image(simulated.exact)},
                     {"simulator_emulated.exr", picture_image(simulated.emulated)}});
  if (!options_.image_directory.empty()) write_gallery_images(result, *reference.image, rendering.image, evaluation);
  result.evaluation = std::move(evaluation);
  return result;
}

CaseRunner::SimulatedPair CaseRunner::simulate_both(const scene::Scene& scene,
                                                    const std::vector<pass::ObjectProgram>& programs,
                                                    Precision precision, CachedReference& cached) {
  if (!cached.gbuffer) cached.gbuffer = gl::rasterize_gbuffer(scene, simulator_attributes, 0);
  std::vector<gl::GBuffer> gbuffers(programs.size(), *cached.gbuffer);
  reference::SimulationOptions options;
  options.mode = reference::SimulationMode::exact;
  options.precision = precision;  // exact mode keeps rgba8's [0, 1] range (pass_simulator.h)
  SimulatedPair pair;
  pair.exact = reference::simulate_passes(scene, gbuffers, programs, builtin_textures_only(), options);
  options.mode = reference::SimulationMode::emulate;
  pair.emulated = reference::simulate_passes(scene, gbuffers, programs, builtin_textures_only(), options);
  return pair;
}

void CaseRunner::write_artifacts(CaseResult& result, const image::Image& reference, const image::Image& test,
                                 const CaseEvaluation& evaluation,
                                 const std::vector<std::pair<std::string, image::Image>>& more) {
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
    for (const auto& [name, picture] : more) images.emplace_back(name, &picture);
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
