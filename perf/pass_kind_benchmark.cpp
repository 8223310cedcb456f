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

#include "core/gl/pass_executor.h"
#include "perf/benchmark_main.h"
#include "perf/pass_programs.h"

namespace {

using namespace mpshade;
using perf::PassKind;

constexpr int size = 256;
constexpr int passes_per_program = 32;

void run_pass_kind(benchmark::State& state, PassKind kind, Precision precision) {
  perf::benchmark_context();
  scene::Scene scene = perf::quad_scene(size);
  pass::PassProgram program = perf::program_of(kind, passes_per_program);
  pass::PassProgram baseline = perf::program_of(kind, 0);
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
      std::string name = std::string("pass/") + perf::kind_name(kind) + "/" + std::string(precision_name(precision));
      benchmark::RegisterBenchmark(name.c_str(), run_pass_kind, kind, precision)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime();  // wall time of the frame alone: llvmpipe renders on its own threads
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  return mpshade::perf::run_registered_benchmarks(argc, argv);
}
