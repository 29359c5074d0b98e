// Rendering speed of synthetic scenes: `camruler_bench_synth` prints the wall time per scene
// (all cores, cv::parallel_for_) for the sizes used by tests (1600x1200, supersample 2) and by
// the end-to-end benchmark (4000x3000, supersample 1).
#include "camruler/synth/scene.h"

#include <benchmark/benchmark.h>

namespace {

camruler::synth::SceneSpec spec_for(int width, int height, int supersample) {
  camruler::synth::RandomSceneOptions o;
  o.width = width;
  o.height = height;
  o.max_boxes = 2;
  o.min_tilt_deg = 5;
  o.max_tilt_deg = 20;
  o.lighting = camruler::synth::Lighting::kDaylight;
  camruler::synth::SceneSpec s = camruler::synth::random_scene(o, 11);
  s.supersample = supersample;
  return s;
}

void BM_RenderScene(benchmark::State& state) {
  const auto spec = spec_for(int(state.range(0)), int(state.range(1)), int(state.range(2)));
  for (auto _ : state) benchmark::DoNotOptimize(camruler::synth::render_scene(spec));
  state.counters["Mrays"] =
      double(state.range(0) * state.range(1) * state.range(2) * state.range(2)) / 1e6;
}
BENCHMARK(BM_RenderScene)
    ->Args({1600, 1200, 2})
    ->Args({1600, 1200, 1})
    ->Args({4000, 3000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RenderSceneDistorted(benchmark::State& state) {
  auto spec = spec_for(1600, 1200, 2);
  spec.camera.distortion = {-0.15, 0.02, 0.0005, -0.0005, 0};
  for (auto _ : state) benchmark::DoNotOptimize(camruler::synth::render_scene(spec));
}
BENCHMARK(BM_RenderSceneDistorted)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RandomScene(benchmark::State& state) {
  camruler::synth::RandomSceneOptions o;
  o.max_boxes = 2;
  o.allow_overhang = true;
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(camruler::synth::random_scene(o, ++seed));
}
BENCHMARK(BM_RandomScene)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
