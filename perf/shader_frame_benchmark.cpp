// Warm frame time of whole shaders: the five shaders of Peercy et al. 2000 Table 1 (celtic, leaves, bump,
// shipRockRot, toon, as ported in corpus/published) and twelve corpus tests chosen for spread (lighting,
// light shaders, varying loops and nested ifs, many live texture variables, long chains, lookup tables,
// two shaders in turn), each at 512 × 512 and each precision. Every iteration is one warm frame of the
// executor (the cold first frame and llvmpipe's JIT are outside the timing), read-back included.
// Counters: passes (the compiler's, per frame, pre-pass aside), MPix_filled (fragments written over all
// passes, occlusion queries), texture_MiB (texture variables, tables and the copy scratch), fps and
// MPix_per_s from the wall time, gpu_ms (GL_TIME_ELAPSED of the frame). Timed frames run without queries; the
// counts and the GPU time come from one untimed warm frame with them. ci/main prints the Table 1 rows.
// targets/SHADER/PRECISION/512: the Table 1 shaders compiled for every target (and for glsl under
// select::perf_reference_limits, counters "glsl_limited_…"), one warm frame of each in turn per iteration, so that
// `TARGET_vs_gl12` (TARGET's median frame time over gl12's) is a ratio measured in the same run under the same load;
// the iteration time is the sum of one frame of each.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "core/gl/pass_executor.h"
#include "core/scene/texture.h"
#include "core/select/target.h"
#include "perf/benchmark_main.h"
#include "perf/corpus_cases.h"
#include "perf/pass_programs.h"

namespace {

using namespace mpshade;
using Clock = std::chrono::steady_clock;

constexpr int frame_size = 512;

struct ShaderCase {
  const char* name;  // the benchmark's name
  const char* test;  // below corpus/
};

// Table 1 of the paper, in its order.
const ShaderCase table1[] = {{"celtic", "published/paper_celtic_sphere"},
                             {"leaves", "published/paper_leaves_f0"},
                             {"bump", "published/paper_bump_quad"},
                             {"shipRockRot", "published/paper_shiprockrot_f0"},
                             {"toon", "published/paper_toon_sphere"}};

const ShaderCase spread[] = {{"diffuse_sphere", "smoke/diffuse_sphere"},
                             {"two_shaders_in_turn", "smoke/two_shaders_in_turn"},
                             {"marble_sphere", "published/paper_marble_sphere"},
                             {"project_on_cylinder", "lighting/0240_project_noise_identity_on_cylinder"},
                             {"spot_light_shader", "lights/light_shader_spot_falloff"},
                             {"dot_length", "varying_floats/dot_length"},
                             {"varying_while_loop", "control/0175_while_grow_below_12_16"},
                             {"varying_if_depth7", "control/0075_varying_if_depth7_with_else_0"},
                             {"eight_lights", "stress/0027_eight_lights_120_statements_0"},
                             {"live_variables_32", "stress/0026_live_variables_32"},
                             {"chain_400", "stress/0012_chain_400_pattern0"},
                             {"generated_125ops", "generated/0160_program_125ops_quad"}};

void shader_frame(benchmark::State& state, std::string test, Precision precision) {
  perf::benchmark_context();
  auto loaded = perf::load_case(perf::source_corpus() + "/" + test + ".shader_test", frame_size);
  if (const auto* error = std::get_if<std::string>(&loaded)) {
    state.SkipWithError(error->c_str());
    return;
  }
  auto compiled = perf::compile_case(std::get<perf::LoadedCase>(loaded), precision);
  if (const auto* error = std::get_if<std::string>(&compiled)) {
    state.SkipWithError(error->c_str());
    return;
  }
  const perf::CompiledCase& shader = *std::get<std::unique_ptr<perf::CompiledCase>>(compiled);
  gl::PassExecutor executor(shader.compiled.scene, scene::builtin_texture);
  gl::ExecutionOptions options;
  options.precision = precision;
  options.statistics = gl::StatisticsLevel::frame;
  executor.run(shader.objects, options);  // cold: JIT and first touch, untimed
  // One warm frame with fragment counts and the frame timer, untimed; the timed frames run without queries.
  const gl::FrameResult counted = executor.run(shader.objects, options);
  options.statistics = gl::StatisticsLevel::none;

  double seconds = 0;
  for (auto _ : state) {
    const Clock::time_point start = Clock::now();
    gl::FrameResult frame = executor.run(shader.objects, options);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    benchmark::DoNotOptimize(frame.pixels.data());
    state.SetIterationTime(elapsed);
    seconds += elapsed;
  }
  const double iterations = static_cast<double>(state.iterations());
  int passes = 0;
  for (const pass::ObjectProgram& object : shader.objects) passes += static_cast<int>(object.program->passes.size());
  const double mpix = static_cast<double>(counted.statistics.pixels_touched) / 1e6;
  state.counters["passes"] = passes;
  state.counters["MPix_filled"] = mpix;
  state.counters["texture_MiB"] = static_cast<double>(counted.statistics.texture_bytes) / (1024.0 * 1024.0);
  state.counters["fps"] = iterations / seconds;
  state.counters["MPix_per_s"] = mpix * iterations / seconds;
  state.counters["gpu_ms"] = counted.statistics.gpu_milliseconds;
}

// One warm frame of `objects` on `executor` without queries, in seconds.
double warm_frame_seconds(gl::PassExecutor& executor, const std::vector<pass::ObjectProgram>& objects,
                          const gl::ExecutionOptions& options) {
  const Clock::time_point start = Clock::now();
  gl::FrameResult frame = executor.run(objects, options);
  benchmark::DoNotOptimize(frame.pixels.data());
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0 : values[values.size() / 2];
}

void target_frames(benchmark::State& state, std::string test, Precision precision) {
  perf::benchmark_context();
  auto loaded = perf::load_case(perf::source_corpus() + "/" + test + ".shader_test", frame_size);
  if (const auto* error = std::get_if<std::string>(&loaded)) {
    state.SkipWithError(error->c_str());
    return;
  }
  struct Compiled {
    std::string target;
    std::unique_ptr<perf::CompiledCase> shader;
    std::unique_ptr<gl::PassExecutor> executor;
    std::vector<double> seconds;
  };
  std::vector<Compiled> targets;
  gl::ExecutionOptions options;
  options.precision = precision;
  options.statistics = gl::StatisticsLevel::none;
  std::vector<std::string> names = select::target_names();
  names.push_back(select::configured_target_name("glsl", select::perf_reference_limits));
  for (const std::string& target : names) {
    auto compiled = perf::compile_case(std::get<perf::LoadedCase>(loaded), precision, target);
    if (const auto* error = std::get_if<std::string>(&compiled)) {
      state.SkipWithError((target + ": " + *error).c_str());
      return;
    }
    Compiled c{target, std::move(std::get<std::unique_ptr<perf::CompiledCase>>(compiled)), nullptr, {}};
    c.executor = std::make_unique<gl::PassExecutor>(c.shader->compiled.scene, scene::builtin_texture);
    c.executor->run(c.shader->objects, options);  // cold: JIT and first touch, untimed
    targets.push_back(std::move(c));
  }
  for (auto _ : state) {
    double total = 0;
    for (Compiled& c : targets) {
      const double seconds = warm_frame_seconds(*c.executor, c.shader->objects, options);
      c.seconds.push_back(seconds);
      total += seconds;
    }
    state.SetIterationTime(total);
  }
  const double gl12_median = median(targets.front().seconds);
  for (const Compiled& c : targets) {
    int passes = 0;
    for (const pass::ObjectProgram& object : c.shader->objects)
      passes += static_cast<int>(object.program->passes.size());
    // A configured target's counters are named for its kind: glsl under limits is "glsl_limited".
    const std::string label =
        c.target.find(':') == std::string::npos ? c.target : c.target.substr(0, c.target.find(':')) + "_limited";
    state.counters[label + "_ms"] = median(c.seconds) * 1e3;
    state.counters[label + "_passes"] = passes;
    if (c.target != targets.front().target && gl12_median > 0)
      state.counters[label + "_vs_" + targets.front().target] = median(c.seconds) / gl12_median;
  }
}

void register_set(const char* prefix, const ShaderCase* begin, const ShaderCase* end) {
  for (Precision precision : all_precisions)
    for (const ShaderCase* c = begin; c != end; ++c) {
      std::string name = std::string(prefix) + "/" + c->name + "/" + std::string(precision_name(precision)) + "/" +
                         std::to_string(frame_size);
      benchmark::RegisterBenchmark(name.c_str(), shader_frame, std::string(c->test), precision)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime();
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_set("table1", std::begin(table1), std::end(table1));
  register_set("corpus", std::begin(spread), std::end(spread));
  for (Precision precision : all_precisions)
    for (const ShaderCase& c : table1) {
      std::string name = std::string("targets/") + c.name + "/" + std::string(precision_name(precision)) + "/" +
                         std::to_string(frame_size);
      benchmark::RegisterBenchmark(name.c_str(), target_frames, std::string(c.test), precision)
          ->Unit(benchmark::kMillisecond)
          ->UseManualTime();
    }
  return mpshade::perf::run_registered_benchmarks(argc, argv);
}
