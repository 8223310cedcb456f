// The fp64 reference interpreter's speed: a 256 × 256 quad shaded by a shader of about 80 syntax-tree
// nodes (texture, lighting, a varying if, a repeat, blend and a colour matrix), the workload issue 4 aims
// to keep under one second on one core. The fp64 ray-cast samples are made once, outside the timing:
// the figure is the interpreter alone. Run: build/bin/interpreter_benchmark (Release preset for figures
// worth quoting).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "core/lang/frontend.h"
#include "core/textures/texture_files.h"
#include "refrender/interpreter.h"
#include "refrender/surface_samples.h"

namespace {

using namespace mpshade;

// 79 nodes in the body as `mpshade check --dump-ast` lists them (literals, references, operators, calls,
// Converts, statements; 17 of them the colour matrix), so heavier than the 50-node target.
constexpr const char* shader_source = R"(
surface bench(parameter color tint = color(0.9, 0.8, 0.7, 1); uniform float gain = 0.5) {
  varying color a;
  FB = texture("ramp");
  a = FB;
  FB = diffuse();
  FB *= a;
  FB += tint * gain;
  FB = blend(color(0.1, 0.2, 0.3, 0.5));
  if (FB[0] > 0.5) FB *= color(0.5, 0.5, 0.5, 1); else FB += color(0.25, 0, 0, 0);
  repeat (3) FB *= 0.9;
  FB = transform(matrix(0,0,1,0, 0,1,0,0, 1,0,0,0, 0,0,0,1));
}
)";

void BM_InterpretQuad256(benchmark::State& state) {
  lang::FrontEndOptions options;
  lang::FrontEndResult shader = lang::parse_and_check_source("bench.isl", shader_source, options);
  if (!shader.ok()) {
    state.SkipWithError(shader.diagnostics->render_all().c_str());
    return;
  }
  scene::Scene scene;
  scene.width = 256;
  scene.height = 256;
  scene.objects.push_back({scene::GeometryKind::quad, scene::Matrix4::identity(), {}, {}});
  scene.lights.push_back(scene::distant_light_toward({1, 1, 2}));
  reference::SurfaceSamples samples = reference::ray_cast_samples(scene);
  reference::ObjectShaders surfaces{{&*shader.program}};
  scene::TextureResolver resolver = textures::texture_resolver("");
  long long node_evaluations = 0;
  for (auto _ : state) {
    reference::Rendering image = reference::interpret(scene, surfaces, samples, resolver);
    benchmark::DoNotOptimize(image.pixels.data());
    node_evaluations += image.node_evaluations;
  }
  state.counters["MPix_per_s"] =
      benchmark::Counter(256.0 * 256.0 * static_cast<double>(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
  // Throughput in the interpreter's own unit: syntax-tree nodes evaluated per second of CPU time.
  state.counters["node_evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(node_evaluations), benchmark::Counter::kIsRate);
  state.counters["nodes_per_frame_pixel"] =
      static_cast<double>(node_evaluations) / (256.0 * 256.0 * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_InterpretQuad256)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
