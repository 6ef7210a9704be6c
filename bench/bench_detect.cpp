// Detect + order + plane lookup on 640x480 frames of the simulated TOF camera (target: median
// <= 2 ms on one core), and cv::findCirclesGrid on the same frames as the peer: its time, how
// often it finds the grid, and its centre error where it does (matched to the nearest true
// centre, since its order is its own).
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/point_lookup.hpp"
#include "handeye/drivers/tof_renderer.hpp"

namespace {

struct Frames {
  handeye::BoardSpec spec;
  std::vector<handeye::Frame> frames;
  std::vector<std::vector<Eigen::Vector2d>> truth;
};

Eigen::Isometry3d camera_to_board(const handeye::BoardSpec& s, double z, double roll, double tilt) {
  const Eigen::Vector3d centre((s.cols - 1) * s.spacing_mm / 2, (s.rows - 1) * s.spacing_mm / 2, 0);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(tilt, Eigen::Vector3d(1, 0.5, 0).normalized()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  Eigen::Isometry3d b2c = Eigen::Isometry3d::Identity();
  b2c.linear() = r;
  b2c.translation() = Eigen::Vector3d(0, 0, z) - r * centre;
  return b2c.inverse();
}

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    handeye::drivers::SimScene scene;
    handeye::drivers::BoardPlacement b;
    b.spec = out.spec;
    scene.board = b;
    const handeye::drivers::TofRenderer renderer(handeye::drivers::TofRendererOptions{}, scene);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Isometry3d c2b = camera_to_board(out.spec, 500 + 50 * i, i * 0.8, 0.1 * i);
      out.frames.push_back(renderer.render(c2b, static_cast<std::uint64_t>(i + 1)));
      std::vector<Eigen::Vector2d> t;
      for (const auto& p :
           handeye::drivers::true_circle_centers_pixel(*scene.board, out.frames.back().camera, c2b))
        t.push_back(*p);
      out.truth.push_back(t);
    }
    return out;
  }();
  return f;
}

void BM_DetectOrderLookup(benchmark::State& state) {
  const Frames& f = frames();
  std::size_t i = 0, found = 0, runs = 0;
  for (auto _ : state) {
    const handeye::Frame& fr = f.frames[i++ % f.frames.size()];
    const handeye::BoardDetection d = handeye::detect_board(fr.intensity, f.spec, {}, &fr.camera);
    if (d.found) {
      const auto pts = handeye::lookup_points(fr.cloud, fr.camera, d, handeye::LookupMethod::plane);
      benchmark::DoNotOptimize(pts.data());
      ++found;
    }
    ++runs;
  }
  state.counters["found_fraction"] = static_cast<double>(found) / runs;
}
BENCHMARK(BM_DetectOrderLookup)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_DetectOnly(benchmark::State& state) {
  const Frames& f = frames();
  std::size_t i = 0;
  double err_sum = 0, err_max = 0;
  std::size_t err_n = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.frames.size();
    const handeye::BoardDetection d =
        handeye::detect_board(f.frames[k].intensity, f.spec, {}, &f.frames[k].camera);
    if (d.found && i <= f.frames.size())
      for (const auto& c : d.circles) {
        const double e = (c.center_px - f.truth[k][c.index]).norm();
        err_sum += e;
        err_max = std::max(err_max, e);
        ++err_n;
      }
  }
  state.counters["mean_centre_error_px"] = err_n ? err_sum / err_n : -1.0;
  state.counters["max_centre_error_px"] = err_n ? err_max : -1.0;
}
BENCHMARK(BM_DetectOnly)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The peer on the same frames. With OpenCV's default blob detector it finds no grid: its colour
// filter samples the binarized image at each blob's centre, which is on the light cross of our
// circles, so every disc is rejected (0-9 of 20 blobs survive). `fair`: colour filter off (then
// all 20 discs are found in every frame) and CALIB_CB_CLUSTERING, because the default graph
// search fails when the board is turned by about 90° (it then wants (rows, cols)).
void find_circles_grid(benchmark::State& state, bool fair) {
  const Frames& f = frames();
  cv::SimpleBlobDetector::Params params;
  if (fair) params.filterByColor = false;
  const cv::Ptr<cv::FeatureDetector> blobs = cv::SimpleBlobDetector::create(params);
  const int flags = cv::CALIB_CB_SYMMETRIC_GRID | (fair ? cv::CALIB_CB_CLUSTERING : 0);
  std::size_t i = 0, found = 0, runs = 0;
  double err_sum = 0, err_max = 0;
  std::size_t err_n = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.frames.size();
    std::vector<cv::Point2f> centres;
    const bool ok = cv::findCirclesGrid(f.frames[k].intensity, cv::Size(f.spec.cols, f.spec.rows),
                                        centres, flags, blobs);
    ++runs;
    if (!ok) continue;
    ++found;
    if (i <= f.frames.size())
      for (const auto& c : centres) {
        double best = 1e9;
        for (const auto& t : f.truth[k])
          best = std::min(best, std::hypot(c.x - t.x(), c.y - t.y()));
        err_sum += best;
        err_max = std::max(err_max, best);
        ++err_n;
      }
  }
  state.counters["found_fraction"] = static_cast<double>(found) / runs;
  state.counters["mean_centre_error_px"] = err_n ? err_sum / err_n : -1.0;
  state.counters["max_centre_error_px"] = err_n ? err_max : -1.0;
}
void BM_OpenCvFindCirclesGrid(benchmark::State& state) {
  find_circles_grid(state, false);
}
void BM_OpenCvFindCirclesGridFair(benchmark::State& state) {
  find_circles_grid(state, true);
}
BENCHMARK(BM_OpenCvFindCirclesGrid)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_OpenCvFindCirclesGridFair)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
