// Fill rate of every pass kind the executor emits, per precision, at 256², 512² and 1024², beside a bare
// OpenGL frame of the same passes with the same GL state drawn by a minimal program (perf/bare_gl.h), in the
// same process and the same iteration (order alternated), so that `vs_bare` = bare frame time ÷ executor
// frame time is a ratio measured under one load. 1 means the executor costs what the GL charges; issue 18's
// work is to bring it there.
//
// A frame is: clear, depth pre-pass, `passes_per_frame` passes of the kind, read-back — on both sides.
// Counters: MPix_per_s (executor: passes × pixels per pass ÷ wall time of the warm frame), bare_MPix_per_s,
// vs_bare. Pixels per pass: the fragments a geometry pass writes (occlusion count, checked equal on both
// sides), else the object's screen box (what copies, queries and clears process). Run:
// build/bin/fill_rate_benchmark [--benchmark_filter=/512/] (Release preset for figures worth quoting).
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <string>

#include "core/gl/pass_executor.h"
#include "perf/bare_gl.h"
#include "perf/benchmark_main.h"
#include "perf/pass_programs.h"

namespace {

using namespace mpshade;
using perf::PassKind;
using Clock = std::chrono::steady_clock;

constexpr int passes_per_frame = 16;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void fill_rate(benchmark::State& state, PassKind kind, Precision precision, int size) {
  perf::benchmark_context();
  scene::Scene scene = perf::quad_scene(size);
  pass::PassProgram program = perf::program_of(kind, passes_per_frame);
  const std::vector<pass::ObjectProgram> objects{pass::ObjectProgram{0, &program, {}}};
  gl::PassExecutor executor(scene, scene::builtin_texture);
  perf::BareFrame bare(scene, kind, precision);
  gl::ExecutionOptions options;
  options.precision = precision;
  options.statistics = gl::StatisticsLevel::frame;

  // Warm-up frames (llvmpipe's JIT, first touch of every texture), and the check that both sides fill alike.
  gl::FrameResult first = executor.run(objects, options);
  options.statistics = gl::StatisticsLevel::none;  // timed frames: no queries, as a user's render without --stats
  const long long executor_pixels = first.statistics.passes.back().pixels_touched;
  const long long bare_pixels = bare.run(passes_per_frame);
  if (executor_pixels != bare_pixels) {
    state.SkipWithError(("the executor's pass wrote " + std::to_string(executor_pixels) + " fragments, the bare one " +
                         std::to_string(bare_pixels))
                            .c_str());
    return;
  }
  const long long pixels_per_pass = executor_pixels > 0 ? executor_pixels : bare.box_pixels();

  // Constant-colour and scale-and-bias kinds are also timed against the bare pass that reads its values from
  // uniforms, as the executor does (perf/bare_gl.h): vs_bare_uniform separates the driver's literal-constant
  // specialisation from the executor's own overhead.
  std::unique_ptr<perf::BareFrame> bare_uniform;
  if (perf::has_uniform_reference(kind)) {
    bare_uniform = std::make_unique<perf::BareFrame>(scene, kind, precision, perf::BareConstant::uniform);
    bare_uniform->run(passes_per_frame);  // warm-up
  }
  const int sides = bare_uniform ? 3 : 2;

  double executor_seconds = 0, bare_seconds = 0, bare_uniform_seconds = 0;
  int first_side = 0;
  for (auto _ : state) {
    double executor_time = 0;
    // The sides take turns going first, so that none always runs on a cache the other warmed or cooled.
    for (int turn = 0; turn < sides; ++turn) {
      const int side = (first_side + turn) % sides;
      const Clock::time_point start = Clock::now();
      if (side == 0) {
        gl::FrameResult frame = executor.run(objects, options);
        benchmark::DoNotOptimize(frame.pixels.data());
        executor_time = seconds_since(start);
      } else if (side == 1) {
        benchmark::DoNotOptimize(bare.run(passes_per_frame));
        bare_seconds += seconds_since(start);
      } else {
        benchmark::DoNotOptimize(bare_uniform->run(passes_per_frame));
        bare_uniform_seconds += seconds_since(start);
      }
    }
    executor_seconds += executor_time;
    state.SetIterationTime(executor_time);
    first_side = (first_side + 1) % sides;
  }
  const double pixels =
      static_cast<double>(state.iterations()) * passes_per_frame * static_cast<double>(pixels_per_pass);
  state.counters["MPix_per_s"] = pixels / 1e6 / executor_seconds;
  state.counters["bare_MPix_per_s"] = pixels / 1e6 / bare_seconds;
  state.counters["vs_bare"] = bare_seconds / executor_seconds;
  if (bare_uniform) state.counters["vs_bare_uniform"] = bare_uniform_seconds / executor_seconds;
  state.counters["pixels_per_pass"] = static_cast<double>(pixels_per_pass);
}

void register_all() {
  for (int size : {256, 512, 1024})
    for (Precision precision : all_precisions)
      for (PassKind kind : perf::all_pass_kinds) {
        std::string name = std::string("fill/") + perf::kind_name(kind) + "/" + std::string(precision_name(precision)) +
                           "/" + std::to_string(size);
        benchmark::RegisterBenchmark(name.c_str(), fill_rate, kind, precision, size)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime();  // the executor's frame alone: llvmpipe renders on its own threads
      }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  return mpshade::perf::run_registered_benchmarks(argc, argv);
}
