// Speed of `camruler measure` on a 4000 x 3000 JPEG (a 12-megapixel phone photo), stage by stage
// and end to end. The photo is generated (synth) once, in memory.
//
//   ./build/camruler_bench_measure                     # all stages
//   ./build/camruler_bench_measure --benchmark_filter=EndToEnd
#include "camruler/io/image_loader.h"
#include "camruler/io/measure_json.h"
#include "camruler/measure/measure_pipeline.h"
#include "camruler/measure/object_segmenter.h"
#include "camruler/measure/sheet_detector.h"
#include "camruler/media/image_decoding.h"
#include "camruler/synth/scene.h"

#include <benchmark/benchmark.h>

namespace {

using namespace camruler;

const measure::MeasureOptions kDefaults;

struct Photo {
  std::vector<uint8_t> jpeg;
  cv::Mat bgr;
};

const Photo& photo() {
  static const Photo p = [] {
    synth::RandomSceneOptions o;
    o.width = 4000;
    o.height = 3000;
    o.max_tilt_deg = 20;
    o.lighting = synth::Lighting::kDaylight;
    synth::SceneSpec spec = synth::random_scene(o, 4242);
    spec.supersample = 1;
    spec.jpeg_quality = 92;
    synth::RenderedScene s = synth::render_scene(spec);
    Photo out;
    out.jpeg = s.jpeg;
    out.bgr = std::get<cv::Mat>(io::decode_image(out.jpeg, "bench.jpg"));
    return out;
  }();
  return p;
}

void BM_DecodeJpeg(benchmark::State& state) {
  const Photo& p = photo();
  for (auto _ : state) benchmark::DoNotOptimize(io::decode_image(p.jpeg, "bench.jpg"));
}

void BM_SheetDetection(benchmark::State& state) {
  const Photo& p = photo();
  for (auto _ : state) benchmark::DoNotOptimize(measure::detect_sheet(p.bgr, {}));
}

void BM_Segmentation(benchmark::State& state) {
  const Photo& p = photo();
  const auto sheet = measure::detect_sheet(p.bgr, {});
  if (!sheet.sheet) {
    state.SkipWithError("no sheet found");
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(
        measure::segment_objects(p.bgr, sheet.sheet->sheet_from_image, ReferenceSpec{}, {}));
}

void BM_MeasureImage(benchmark::State& state) {
  const Photo& p = photo();
  for (auto _ : state) benchmark::DoNotOptimize(measure::measure_image(p.bgr, kDefaults));
}

void BM_JsonOutput(benchmark::State& state) {
  const Photo& p = photo();
  const auto report = measure::measure_image(p.bgr, kDefaults);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        io::measure_report_to_json(report, LengthUnit::kMillimetre, "b").dump());
}

// What `camruler measure photo.jpg --json out.json` does after start-up: decode (half size, as
// the CLI does above 8 megapixels), measure, map back to original pixels, JSON.
void BM_EndToEndHalfDecode(benchmark::State& state) {
  const Photo& p = photo();
  size_t objects = 0;
  for (auto _ : state) {
    const cv::Mat image = camruler::media::decode_image(p.jpeg, cv::IMREAD_REDUCED_COLOR_2);
    auto report = measure::measure_image(image, kDefaults);
    measure::scale_report_pixels(report, 2.0, cv::Size(image.cols * 2, image.rows * 2));
    benchmark::DoNotOptimize(
        io::measure_report_to_json(report, LengthUnit::kMillimetre, "b").dump());
    objects = report.objects.size();
  }
  state.counters["objects"] = double(objects);
}

// The same at full resolution (`camruler measure --full-resolution`).
void BM_EndToEnd(benchmark::State& state) {
  const Photo& p = photo();
  size_t objects = 0;
  for (auto _ : state) {
    auto image = io::decode_image(p.jpeg, "bench.jpg");
    const auto report = measure::measure_image(std::get<cv::Mat>(image), kDefaults);
    benchmark::DoNotOptimize(
        io::measure_report_to_json(report, LengthUnit::kMillimetre, "b").dump());
    objects = report.objects.size();
  }
  state.counters["objects"] = double(objects);
}

BENCHMARK(BM_DecodeJpeg)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SheetDetection)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Segmentation)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MeasureImage)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_JsonOutput)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EndToEndHalfDecode)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_EndToEnd)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
