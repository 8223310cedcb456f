// The three oracles of one scene, and where the failing ones first go wrong (see triage.h).
#include "conformance/runner/triage.h"

#include <algorithm>
#include <map>

#include "conformance/metrics/heatmap.h"
#include "core/gl/gbuffer.h"
#include "core/render/multipass_render.h"
#include "core/support/user_error.h"
#include "refrender/pass_simulator.h"
#include "refrender/reference_render.h"

namespace mpshade::conformance {

namespace {

using Pixels = std::vector<std::array<double, 4>>;

const pass::SourceOrigin& origin_of(const pass::Pass& pass) {
  return std::visit([](const auto& p) -> const pass::SourceOrigin& { return p.origin; }, pass);
}

image::Image image_of(int width, int height, const Pixels& pixels) {
  image::Image out(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const auto& p =
          pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
      out.at(x, height - 1 - y) = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]),
                                   static_cast<float>(p[3])};
    }
  return out;
}

// FB after a statement at every pixel that ran it (the last time it ran), per line.
struct StatementRecord {
  Pixels framebuffer;
  std::vector<bool> ran;
};

// (a) located: the first line (in source order) whose FB after it differs beyond the bound.
std::optional<StatementBlame> first_wrong_statement(const std::map<int, StatementRecord>& reference,
                                                    const std::map<int, std::pair<std::string, Pixels>>& simulated,
                                                    int width, int height, double bound) {
  for (const auto& [line, record] : reference) {
    auto found = simulated.find(line);
    if (found == simulated.end()) continue;  // no pass of that line (a uniform statement, folded away)
    // Only the pixels that ran the statement compare: elsewhere the reference's record holds nothing.
    Pixels expected = found->second.second;
    for (std::size_t p = 0; p < expected.size(); ++p)
      if (record.ran[p]) expected[p] = record.framebuffer[p];
    OracleCheck check =
        compiler_check(Fp64Picture{width, height, &expected}, Fp64Picture{width, height, &found->second.second}, bound);
    if (!check.holds()) return StatementBlame{found->second.first, line, check};
  }
  return std::nullopt;
}

}  // namespace

std::variant<TriageReport, std::string> triage(const scene::SceneRequest& request, const TriageSettings& settings) {
  TriageReport report;
  render::MultipassSettings multipass;
  multipass.target = settings.target;
  multipass.precision = settings.precision;

  // The programs: the compiler's, or the given list run on the request's scene.
  std::optional<render::CompiledRequest> compiled;
  std::vector<pass::ObjectProgram> programs;
  scene::Scene scene;
  if (settings.given_programs) {
    auto placed = render::scene_with_shaded_lights(request, multipass);
    if (const auto* failure = std::get_if<render::RenderFailure>(&placed)) return failure->messages;
    scene = std::get<scene::Scene>(placed);
    programs = render::object_programs(*settings.given_programs);
  } else {
    auto result = render::compile_request(request, multipass);
    if (const auto* failure = std::get_if<render::RenderFailure>(&result)) return failure->messages;
    compiled = std::move(std::get<render::CompiledRequest>(result));
    report.messages = compiled->messages;
    scene = compiled->scene;
    programs = render::object_programs(*compiled);
  }
  const int width = scene.width, height = scene.height;
  const std::size_t pixel_count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);

  // The reference, recording FB after every statement.
  std::map<int, StatementRecord> statements;
  reference::ReferenceSettings reference_settings;
  reference_settings.after_statement = [&](int x, int y, int line, const std::array<double, 4>& framebuffer) {
    StatementRecord& record = statements[line];
    if (record.ran.empty()) record.framebuffer.assign(pixel_count, {0, 0, 0, 0}), record.ran.assign(pixel_count, false);
    std::size_t p = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
    record.framebuffer[p] = framebuffer;
    record.ran[p] = true;
  };
  auto referenced = reference::render_reference(request, reference_settings, settings.resolve_texture);
  if (const auto* failure = std::get_if<reference::ReferenceFailure>(&referenced)) return failure->messages;
  const reference::Rendering& fp64 = std::get<reference::ReferenceRendering>(referenced).rendering;
  report.reference = fp64.to_image();

  // GL, reading the framebuffer back after every pass.
  std::vector<Pixels> gl_after;
  multipass.after_pass = [&](int, const pass::SourceOrigin&, const gl::RenderTarget& target) {
    std::vector<gl::Rgba> read = target.read_pixels();
    Pixels pixels(read.size());
    for (std::size_t p = 0; p < read.size(); ++p) pixels[p] = {read[p].r, read[p].g, read[p].b, read[p].a};
    gl_after.push_back(std::move(pixels));
  };
  auto rendered = render::execute_programs(scene, programs, multipass, settings.resolve_texture);
  if (const auto* failure = std::get_if<render::RenderFailure>(&rendered)) return report.messages + failure->messages;
  const render::MultipassRendering& rendering = std::get<render::MultipassRendering>(rendered);
  report.gl = rendering.image;
  report.pass_count = rendering.pass_count;

  // The simulator: exact, keeping FB after the last pass of every line; emulating, keeping FB after every pass.
  std::vector<gl::GBuffer> gbuffers(programs.size(), gl::rasterize_gbuffer(scene, {true, true, false, true, true}, 0));
  std::map<int, std::pair<std::string, Pixels>> after_line;
  reference::SimulationOptions options;
  options.precision = settings.precision;  // exact mode keeps rgba8's [0, 1] range (pass_simulator.h)
  options.after_pass = [&](std::size_t object, int index, const Pixels& framebuffer) {
    const pass::SourceOrigin& origin = origin_of(programs[object].program->passes[static_cast<std::size_t>(index)]);
    if (!origin.file.empty()) after_line[origin.line] = {origin.file, framebuffer};
  };
  reference::SimulatedImage exact;
  reference::SimulatedImage emulated;
  struct Executed {
    std::size_t object;
    int index;
    Pixels framebuffer;
  };
  std::vector<Executed> emulated_after;
  try {
    exact = reference::simulate_passes(scene, gbuffers, programs, settings.resolve_texture, options);
    options.mode = reference::SimulationMode::emulate;
    options.after_pass = [&](std::size_t object, int index, const Pixels& framebuffer) {
      emulated_after.push_back({object, index, framebuffer});
    };
    emulated = reference::simulate_passes(scene, gbuffers, programs, settings.resolve_texture, options);
  } catch (const UserError& failure) {
    return std::string("error: the pass simulator: ") + failure.what() + "\n";
  }
  report.simulator_exact = image_of(width, height, exact.pixels);
  report.simulator_emulated = image_of(width, height, emulated.pixels);

  // The three numbers, as the conformance runner computes them.
  std::vector<const pass::PassProgram*> program_pointers;
  for (const pass::ObjectProgram& object : programs) program_pointers.push_back(object.program);
  const double compiler_bound = compiler_error_bound(program_pointers);
  report.compiler = compiler_check(Fp64Picture{fp64.width, fp64.height, &fp64.pixels},
                                   Fp64Picture{width, height, &exact.pixels}, compiler_bound);
  report.executor = executor_check(Fp64Picture{width, height, &emulated.pixels}, rendering.image, settings.precision,
                                   executor_error_bound(program_pointers, report.pass_count, settings.precision));
  metrics::FlipEvaluator flip;
  testfile::Expectation unbounded;  // without a test file: (c) measured, nothing bounded
  unbounded.non_finite = testfile::NonFiniteRule::reference;
  const testfile::Expectation& expectation = settings.expectation ? *settings.expectation : unbounded;
  report.evaluation = evaluate_case(report.reference, rendering.image, settings.precision, expectation, flip);
  add_oracle_checks(report.evaluation, report.compiler, report.executor, expectation);

  if (!report.compiler.holds())
    report.statement = first_wrong_statement(statements, after_line, width, height, compiler_bound);

  if (!report.executor.holds()) {
    std::size_t executions = std::min(gl_after.size(), emulated_after.size());
    for (std::size_t k = 0; k < executions; ++k) {
      const double bound = executor_error_bound(program_pointers, static_cast<int>(k) + 1, settings.precision);
      OracleCheck check = executor_check(Fp64Picture{width, height, &emulated_after[k].framebuffer},
                                         Fp64Picture{width, height, &gl_after[k]}, settings.precision, bound);
      if (check.holds() && k + 1 < executions) continue;
      PassBlame blame;
      blame.execution = static_cast<int>(k);
      blame.program = emulated_after[k].object;
      blame.pass_index = emulated_after[k].index;
      const pass::Pass& p = programs[blame.program].program->passes[static_cast<std::size_t>(blame.pass_index)];
      blame.pass_text = pass::format_pass(p);
      blame.kind = blame.pass_text.substr(0, blame.pass_text.find(' '));
      blame.origin = origin_of(p);
      blame.check = check;
      blame.simulator = image_of(width, height, emulated_after[k].framebuffer);
      blame.gl = image_of(width, height, gl_after[k]);
      metrics::Plane map(width, height);
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          std::size_t at = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
          Pixels one_e{emulated_after[k].framebuffer[at]}, one_g{gl_after[k][at]};
          OracleCheck pixel =
              executor_check(Fp64Picture{1, 1, &one_e}, Fp64Picture{1, 1, &one_g}, settings.precision, bound);
          map.at(x, height - 1 - y) = std::min(1.0, pixel.error / bound);
        }
      blame.heatmap = metrics::heatmap_image(map);
      report.pass = std::move(blame);
      break;
    }
  }
  return report;
}

}  // namespace mpshade::conformance
