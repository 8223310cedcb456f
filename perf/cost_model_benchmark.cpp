// Whether the estimated-time cost model earns its name: shaders compiled under both cost models (passes and
// time), their frames run in turn in the same iteration on a 512 × 512 lit quad, and the median ratio of their
// wall times reported (`time_over_passes` < 1: the time model's program is faster).
//
// Run: build/bin/cost_model_benchmark. Each case also reports both programs' pass counts. A ratio at or above
// 1 on a case the time model changed means its cost table no longer describes the machine.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/gl/offscreen_context.h"
#include "core/gl/pass_executor.h"
#include "core/render/shader_compilation.h"
#include "core/select/gl12.h"
#include "perf/benchmark_main.h"

namespace {

using namespace mpshade;

struct BenchmarkShader {
  const char* name;
  const char* source;
};

// Lighting values read more than once: what the time model saves and the pass model draws again.
const BenchmarkShader shaders[] = {
    {"diffuse_used_twice", R"(surface diffuse_used_twice() {
  FB = diffuse();
  varying color light = FB;
  FB = texture("noise");
  FB *= light;
  FB *= 0.5;
  FB += light;
})"},
    {"specular_used_three_times", R"(surface specular_used_three_times() {
  FB = specular(20);
  varying color highlight = FB;
  FB = texture("checker");
  FB *= highlight;
  FB += highlight;
  FB *= color(0.5, 0.6, 0.7, 1);
  FB += highlight;
})"},
    {"texture_used_twice", R"(surface texture_used_twice() {
  FB = texture("noise");
  varying color grain = FB;
  FB = diffuse();
  FB *= grain;
  FB += grain;
})"},
};

gl::OffscreenContext& context() {
  static gl::OffscreenContext instance;
  return instance;
}

pass::PassProgram compile(const BenchmarkShader& shader, select::CostModel model) {
  render::CompileSettings settings;
  settings.cost_model = model;
  settings.uniforms.numdirectlights = 1;
  std::string messages;
  std::optional<render::CompiledShader> compiled =
      render::compile_shader({shader.name, shader.source, "isl"}, settings, messages);
  if (!compiled) throw std::runtime_error(messages);
  return compiled->selection.program;
}

void run_both_models(benchmark::State& state, const BenchmarkShader& shader) {
  context();
  scene::Scene scene;
  scene.width = 512;
  scene.height = 512;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}));
  const pass::PassProgram by_passes = compile(shader, select::CostModel::passes);
  const pass::PassProgram by_time = compile(shader, select::CostModel::estimated_time);
  gl::PassExecutor executor(scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  using Clock = std::chrono::steady_clock;
  double passes_seconds = 0, time_seconds = 0;
  // The two frames alternate which runs first: a frame run right after another is measurably slower (a
  // shader whose two programs are the same shows a ratio of 1 only so).
  bool passes_first = true;
  std::vector<double> ratios;  // per pair of iterations: the median resists the other load of a shared machine
  double pair_passes = 0, pair_time = 0;
  for (auto _ : state) {
    const pass::PassProgram* order[2] = {&by_passes, &by_time};
    if (!passes_first) std::swap(order[0], order[1]);
    double seconds[2];
    for (int i = 0; i < 2; ++i) {
      Clock::time_point start = Clock::now();
      gl::FrameResult frame = executor.run({pass::ObjectProgram{0, order[i], {}}}, options);
      benchmark::DoNotOptimize(frame.pixels.data());
      seconds[i] = std::chrono::duration<double>(Clock::now() - start).count();
    }
    const double passes_frame = passes_first ? seconds[0] : seconds[1];
    const double time_frame = passes_first ? seconds[1] : seconds[0];
    passes_seconds += passes_frame;
    time_seconds += time_frame;
    pair_passes += passes_frame;
    pair_time += time_frame;
    if (!passes_first) {  // both orders seen: one ratio per pair, free of the order's bias
      ratios.push_back(pair_time / pair_passes);
      pair_passes = pair_time = 0;
    }
    state.SetIterationTime(seconds[0] + seconds[1]);
    passes_first = !passes_first;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["passes_model_ms"] = passes_seconds * 1e3 / iterations;
  state.counters["time_model_ms"] = time_seconds * 1e3 / iterations;
  if (ratios.empty()) ratios.push_back(time_seconds / passes_seconds);  // a single iteration
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  state.counters["time_over_passes"] = ratios[ratios.size() / 2];
  state.counters["passes_model_passes"] = static_cast<double>(by_passes.passes.size());
  state.counters["time_model_passes"] = static_cast<double>(by_time.passes.size());
}

void register_all() {
  for (const BenchmarkShader& shader : shaders)
    benchmark::RegisterBenchmark((std::string("cost_model/") + shader.name).c_str(), run_both_models, shader)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  return mpshade::perf::run_registered_benchmarks(argc, argv);
}
