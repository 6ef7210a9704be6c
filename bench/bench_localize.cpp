// Detection + segmentation + sphere fit on one 640x480 frame (four peaches, one behind a leaf),
// on one core: the budget is 30 ms (docs/localization.md). Run:
//   build/bench/bench_localize --benchmark_repetitions=10 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "../tests/support/peach_scene.hpp"
#include "handeye/core/color_peach_detector.hpp"
#include "handeye/core/depth_cloud.hpp"
#include "handeye/core/peach_localization.hpp"
#include "handeye/core/range_calibration.hpp"

namespace {

handeye::Frame scene_frame() {
  handeye::test::PeachScene scene;
  scene.peaches = {{{-90, -20, 860}, 34.0},
                   {{-25, -25, 875}, 31.0},
                   {{60, 40, 880}, 36.0},
                   {{150, -60, 700}, 30.0}};
  scene.leaves.push_back({{135, -60, 650}, 35, 14, 0.9});
  return handeye::test::render(scene);
}

void BM_LocalizePeaches(benchmark::State& state) {
  cv::setNumThreads(1);
  const handeye::Frame frame = scene_frame();
  const handeye::ColorPeachDetector detector;
  const Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  std::size_t peaches = 0;
  for (auto _ : state) {
    const auto result = handeye::localize_peaches(frame, detector, camera_to_end, std::nullopt);
    peaches = result.peaches.size();
    benchmark::DoNotOptimize(peaches);
  }
  state.counters["peaches"] = static_cast<double>(peaches);
}
BENCHMARK(BM_LocalizePeaches)->Unit(benchmark::kMillisecond);

void BM_ColorDetection(benchmark::State& state) {
  cv::setNumThreads(1);
  const handeye::Frame frame = scene_frame();
  const handeye::ColorPeachDetector detector;
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(frame.color));
}
BENCHMARK(BM_ColorDetection)->Unit(benchmark::kMillisecond);

// The TOF range correction that runs before localization (range_calibration.hpp): every valid
// pixel through two lookup tables, the cloud rebuilt. A model of the fitted size (15 spline
// segments, 12 amplitude knots); the values do not change the cost.
void BM_RangeCorrection(benchmark::State& state) {
  const handeye::Frame frame = scene_frame();
  std::vector<double> s(18), g(12);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = 2.0 * std::sin(0.9 * static_cast<double>(i));
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.5 * static_cast<double>(g.size() - 1 - i);
  const handeye::RangeCalibration calibration(450, 1300, s, 15, 225, g, 500, 1.0);
  const cv::Mat rays = handeye::ray_table(frame.camera);
  int corrected = 0;
  for (auto _ : state) {
    handeye::Frame f = frame;
    f.depth = frame.depth.clone();
    corrected = calibration.apply(f, rays).corrected;
    benchmark::DoNotOptimize(f.cloud.data);
  }
  state.counters["pixels"] = corrected;
}
BENCHMARK(BM_RangeCorrection)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
