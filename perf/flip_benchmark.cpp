// Google Benchmark suite for the image metrics: LDR-FLIP and HDR-FLIP of a 512 × 512 pair, and the numeric
// metrics, so that a change to the metrics' cost shows up on the perf dashboard.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "conformance/metrics/flip.h"
#include "conformance/metrics/numeric.h"
#include "conformance/metrics/statistics.h"
#include "core/image/image.h"

namespace {

using mpshade::image::Image;

// A reproducible picture: smooth gradients (what renders look like) plus a little LCG noise (aliasing).
Image benchmark_image(int size, std::uint32_t seed, float noise_amplitude, float scale) {
  Image picture(size, size);
  std::uint32_t state = seed;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      state = state * 1664525u + 1013904223u;
      const float noise = noise_amplitude * (static_cast<float>(state >> 8) / 16777216.0f - 0.5f);
      const float u = static_cast<float>(x) / size, v = static_cast<float>(y) / size;
      picture.at(x, y) = {scale * (u + noise), scale * (v + noise), scale * (0.5f * (u + v) + noise), 1.0f};
    }
  }
  return picture;
}

void BM_LdrFlip512(benchmark::State& state) {
  const Image reference = benchmark_image(512, 1, 0.02f, 1.0f), test = benchmark_image(512, 2, 0.06f, 1.0f);
  for (auto _ : state) benchmark::DoNotOptimize(mpshade::metrics::ldr_flip(reference, test));
  state.SetItemsProcessed(state.iterations() * 512 * 512);
}
BENCHMARK(BM_LdrFlip512)->Unit(benchmark::kMillisecond);

// The conformance runner's case: one evaluator compares many pairs of one size, so its planes are reused.
void BM_LdrFlip512Reused(benchmark::State& state) {
  const Image reference = benchmark_image(512, 1, 0.02f, 1.0f), test = benchmark_image(512, 2, 0.06f, 1.0f);
  mpshade::metrics::FlipEvaluator evaluator;
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.ldr(reference, test).values.data());
  state.SetItemsProcessed(state.iterations() * 512 * 512);
}
BENCHMARK(BM_LdrFlip512Reused)->Unit(benchmark::kMillisecond);

void BM_HdrFlip512(benchmark::State& state) {
  const Image reference = benchmark_image(512, 1, 0.02f, 8.0f), test = benchmark_image(512, 2, 0.06f, 8.0f);
  int exposures = 0;
  for (auto _ : state) {
    const mpshade::metrics::HdrFlipResult result = mpshade::metrics::hdr_flip(reference, test);
    exposures = result.exposures.count;
    benchmark::DoNotOptimize(result.map.values.data());
  }
  state.counters["exposures"] = exposures;
  state.SetItemsProcessed(state.iterations() * 512 * 512);
}
BENCHMARK(BM_HdrFlip512)->Unit(benchmark::kMillisecond);

void BM_FlipStatistics512(benchmark::State& state) {
  const Image reference = benchmark_image(512, 1, 0.02f, 1.0f), test = benchmark_image(512, 2, 0.06f, 1.0f);
  const mpshade::metrics::Plane map = mpshade::metrics::ldr_flip(reference, test);
  for (auto _ : state) benchmark::DoNotOptimize(mpshade::metrics::summarize(map));
}
BENCHMARK(BM_FlipStatistics512)->Unit(benchmark::kMillisecond);

void BM_NumericMetrics512(benchmark::State& state) {
  const Image reference = benchmark_image(512, 1, 0.02f, 1.0f), test = benchmark_image(512, 2, 0.06f, 1.0f);
  for (auto _ : state) {
    benchmark::DoNotOptimize(mpshade::metrics::numeric_metrics(reference, test));
    benchmark::DoNotOptimize(mpshade::metrics::ulp_metrics(reference, test, mpshade::metrics::FloatFormat::binary16));
    benchmark::DoNotOptimize(mpshade::metrics::non_finite_census(reference, test));
  }
}
BENCHMARK(BM_NumericMetrics512)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
