// Render the reference (cached per test) and the multipass image, evaluate, write failure images.
#include "conformance/runner/case_runner.h"

#include <chrono>
#include <filesystem>

#include "conformance/metrics/heatmap.h"
#include "core/image/exr_file.h"
#include "core/render/multipass_render.h"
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

std::string reproduce_commands(const std::string& path, Precision precision) {
  std::string p(precision_name(precision));
  return "mpshade ref " + path + " -o ref.exr && mpshade render " + path + " --precision " + p + " -o " + p +
         ".exr && mpshade diff ref.exr " + p + ".exr --heatmap flip.png && mpshade triage " + path + " --precision " +
         p;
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

CaseResult CaseRunner::run(const testfile::TestFile& test, const std::string& test_id, Precision precision) {
  CaseResult result;
  result.test_id = test_id;
  result.precision = precision;
  result.reproduce = reproduce_commands(test.path, precision);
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
  render::MultipassSettings settings;
  settings.precision = precision;
  auto compiled_request = render::compile_request(testfile::scene_request(test), settings);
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
  result.pass_count = rendering.pass_count;
  result.pixels_filled = rendering.statistics.pixels_touched;
  result.gpu_milliseconds = rendering.statistics.gpu_milliseconds;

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
  result.metrics_milliseconds = milliseconds_since(start);
  result.status = evaluation.status;
  result.message = evaluation.explanation;
  if (evaluation.status == CaseStatus::fail)
    write_artifacts(result, *reference.image, rendering.image, evaluation,
                    {{"simulator_exact.exr", picture_image(simulated.exact)},
                     {"simulator_emulated.exr", picture_image(simulated.emulated)}});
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
    for (const auto& [name, picture] : more) images.emplace_back(name, &picture);
    for (const auto& [name, picture] : images) {
      image::write_exr(*picture, folder / name);
      result.artifacts.push_back((folder / name).string());
    }
  } catch (const UserError& failure) {
    result.message += "(could not write the failure images into " + folder.string() + ": " + failure.what() + ")\n";
  }
}

}  // namespace mpshade::conformance
