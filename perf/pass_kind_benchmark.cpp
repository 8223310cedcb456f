// What one pass of each kind costs on this machine's llvmpipe, per precision: the measurements behind the
// estimated-time cost model of core/select and the fill rates of the perf dashboard.
//
// Each case runs a program of 32 identical passes over a 256 × 256 quad (65536 pixels per pass) and, in the
// same iteration, the same frame without those passes, so that `marginal_us_per_pass` — what one more pass
// of the kind adds to a frame's wall time — excludes the frame's fixed costs (framebuffer set-up, depth
// pre-pass, read-back). It also reports GL_TIME_ELAPSED per pass and the fill rate. Run:
// build/bin/pass_kind_benchmark; the marginal costs of one run, as ratios, are the estimated-time cost model
// of core/select (core/select/README.md, "Cost models").
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "core/gl/offscreen_context.h"
#include "core/gl/pass_executor.h"
#include "core/pass/pass.h"

namespace {

using namespace mpshade;

constexpr int size = 256;
constexpr int passes_per_program = 32;

gl::OffscreenContext& context() {
  static gl::OffscreenContext instance;
  return instance;
}

scene::Scene quad_scene() {
  scene::Scene scene;
  scene.width = size;
  scene.height = size;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}));
  return scene;
}

pass::PassState geometry_state(bool blend) {
  pass::PassState state;
  state.depth = {true, pass::Comparison::equal, false};
  if (blend)
    state.blend = {true, pass::BlendEquation::add, pass::BlendFactor::destination_colour, pass::BlendFactor::zero};
  return state;
}

enum class PassKind {
  constant,
  constant_blended,
  texture,
  diffuse,
  specular,
  colour_matrix,
  lookup,
  scale_bias,
  dependent_read,
  save,
  restore
};

const char* kind_name(PassKind kind) {
  switch (kind) {
    case PassKind::constant: return "geom_constant";
    case PassKind::constant_blended: return "geom_constant_blended";
    case PassKind::texture: return "geom_texture";
    case PassKind::diffuse: return "geom_diffuse";
    case PassKind::specular: return "geom_specular";
    case PassKind::colour_matrix: return "copy_colour_matrix";
    case PassKind::lookup: return "copy_lookup";
    case PassKind::scale_bias: return "copy_scale_bias";
    case PassKind::dependent_read: return "copy_dependent_read";
    case PassKind::save: return "copytex";
    case PassKind::restore: return "geom_restore";
  }
  return "?";
}

// The frame of `kind` with `count` passes of it (0: the baseline the marginal cost is measured against).
pass::PassProgram program_of(PassKind kind, int count) {
  pass::PassProgram program;
  program.texture_variable_count = 1;
  pass::LookupTable table{"identity", 256, {}};
  for (auto& channel : table.entries)
    for (int i = 0; i < 256; ++i) channel.push_back(i / 255.0);
  program.lookup_tables.push_back(table);
  program.passes.emplace_back(pass::CopyTexturePass{0, {}});  // so restores read a defined texture
  for (int i = 0; i < count; ++i) {
    switch (kind) {
      case PassKind::constant:
        program.passes.emplace_back(
            pass::GeomPass{pass::ConstantColour{{0.5, 0.5, 0.5, 1}, -1}, {}, geometry_state(false), {}});
        break;
      case PassKind::constant_blended:
        program.passes.emplace_back(
            pass::GeomPass{pass::ConstantColour{{0.99, 0.99, 0.99, 1}, -1}, {}, geometry_state(true), {}});
        break;
      case PassKind::texture:
        program.passes.emplace_back(pass::GeomPass{
            pass::TextureLookup{"noise", scene::Matrix4::identity(), {1, 1, 1, 1}}, {}, geometry_state(false), {}});
        break;
      case PassKind::diffuse:
        program.passes.emplace_back(
            pass::GeomPass{pass::Lighting{pass::LightingTerm::diffuse, 0, {}}, {}, geometry_state(false), {}});
        break;
      case PassKind::specular:
        program.passes.emplace_back(
            pass::GeomPass{pass::Lighting{pass::LightingTerm::specular, 30, {}}, {}, geometry_state(false), {}});
        break;
      case PassKind::colour_matrix: program.passes.emplace_back(pass::CopyPass{pass::ColourMatrix{}, {}, {}}); break;
      case PassKind::lookup: program.passes.emplace_back(pass::CopyPass{pass::ChannelLookup{0}, {}, {}}); break;
      case PassKind::scale_bias:
        program.passes.emplace_back(pass::CopyPass{pass::ScaleBias{{0.5, 0.5, 0.5, 1}, {0.25, 0.25, 0.25, 0}}, {}, {}});
        break;
      case PassKind::dependent_read:
        program.passes.emplace_back(pass::CopyPass{pass::DependentRead{"noise"}, {}, {}});
        break;
      case PassKind::save: program.passes.emplace_back(pass::CopyTexturePass{0, {}}); break;
      case PassKind::restore:
        program.passes.emplace_back(pass::GeomPass{pass::RestoreVariable{0}, {}, geometry_state(false), {}});
        break;
    }
  }
  return program;
}

void run_pass_kind(benchmark::State& state, PassKind kind, Precision precision) {
  context();
  scene::Scene scene = quad_scene();
  pass::PassProgram program = program_of(kind, passes_per_program);
  pass::PassProgram baseline = program_of(kind, 0);
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  options.precision = precision;
  using Clock = std::chrono::steady_clock;
  double gpu_milliseconds = 0;
  double frame_seconds = 0, baseline_seconds = 0;
  for (auto _ : state) {
    Clock::time_point start = Clock::now();
    gl::FrameResult frame = executor.run({pass::ObjectProgram{0, &program, {}}}, options);
    Clock::time_point middle = Clock::now();
    gl::FrameResult empty = executor.run({pass::ObjectProgram{0, &baseline, {}}}, options);
    Clock::time_point end = Clock::now();
    frame_seconds += std::chrono::duration<double>(middle - start).count();
    baseline_seconds += std::chrono::duration<double>(end - middle).count();
    state.SetIterationTime(std::chrono::duration<double>(middle - start).count());
    for (const gl::PassStatistics& p : frame.statistics.passes) gpu_milliseconds += p.gpu_milliseconds;
    benchmark::DoNotOptimize(frame.pixels.data());
    benchmark::DoNotOptimize(empty.pixels.data());
  }
  const double iterations = static_cast<double>(state.iterations());
  const double passes = iterations * (passes_per_program + 1);
  state.counters["marginal_us_per_pass"] = (frame_seconds - baseline_seconds) * 1e6 / (iterations * passes_per_program);
  state.counters["baseline_frame_ms"] = baseline_seconds * 1e3 / iterations;
  state.counters["gpu_us_per_pass"] = gpu_milliseconds * 1000 / passes;
  state.counters["MPix_per_s"] = passes * size * size / 1e6 / frame_seconds;
}

void register_all() {
  for (Precision precision : all_precisions)
    for (PassKind kind : {PassKind::constant, PassKind::constant_blended, PassKind::texture, PassKind::diffuse,
                          PassKind::specular, PassKind::colour_matrix, PassKind::lookup, PassKind::scale_bias,
                          PassKind::dependent_read, PassKind::save, PassKind::restore}) {
      std::string name = std::string("pass/") + kind_name(kind) + "/" + std::string(precision_name(precision));
      benchmark::RegisterBenchmark(name.c_str(), run_pass_kind, kind, precision)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime();  // wall time of the frame alone: llvmpipe renders on its own threads
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
