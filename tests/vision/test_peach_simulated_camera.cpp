// Peach localization on frames of the real simulated TOF camera (drivers/SimulatedCamera), whose
// renderer has its own ray caster, lens distortion, amplitude-dependent range noise and bias,
// wiggling, dropouts and flying pixels at silhouettes: the core tests' own renderer
// (tests/support/peach_scene.hpp) has none of those. Ground truth: the scene's sphere centres.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <vector>

#include "handeye/core/color_peach_detector.hpp"
#include "handeye/core/dnn_peach_detector.hpp"
#include "handeye/core/peach_localization.hpp"
#include "handeye/core/range_calibration.hpp"
#include "handeye/drivers/simulated_camera.hpp"
#include "support/board_range_sweep.hpp"

using namespace handeye;
using namespace handeye::drivers;

namespace {

// The camera at the base origin looking along +z (so base = camera frame), a dull far wall,
// light from behind the camera.
SimScene orchard_scene() {
  SimScene scene;
  BackgroundPlane wall;
  wall.normal = {0, 0, 1};
  wall.offset_mm = 1700.0;
  wall.bgr = {95, 105, 115};
  scene.planes.push_back(wall);
  scene.light_direction = {-0.3, -0.4, -1.0};
  return scene;
}

Peach peach_at(const Eigen::Vector3d& centre, double radius) {
  Peach p;
  p.center_base = centre;
  p.radius_mm = radius;
  p.blush_direction = {0.3, -0.5, -1.0};  // the blush partly toward the camera
  return p;
}

// The simulator's default noise, or the same without its systematic range errors (amplitude
// bias, wiggling): random range noise, dropouts and flying pixels stay.
TofNoise default_noise(bool systematic) {
  TofNoise n;
  if (!systematic) n.amplitude_bias_mm = n.wiggle_amplitude_mm = 0.0;
  return n;
}

// Upper bound of the systematic range error the simulator adds (tof_noise.hpp): amplitude bias
// in [0, amplitude_bias_mm], wiggling within ±wiggle_amplitude_mm.
double systematic_bound(const TofNoise& n) {
  return n.amplitude_bias_mm + n.wiggle_amplitude_mm;
}

Frame capture(const SimScene& scene, std::uint64_t seed, const TofNoise& noise) {
  SimulatedCameraConfig config;
  config.renderer.noise = noise;
  config.renderer.noise.seed = seed;
  SimulatedCamera camera(config, scene);
  camera.open();
  return camera.capture();
}

PeachLocalization locate(const Frame& frame) {
  return localize_peaches(frame, ColorPeachDetector(), Eigen::Isometry3d::Identity(), std::nullopt);
}

const LocalizedPeach* nearest(const PeachLocalization& l, const Eigen::Vector3d& truth) {
  const LocalizedPeach* best = nullptr;
  for (const auto& p : l.peaches)
    if (!best || (p.center_camera - truth).norm() < (best->center_camera - truth).norm()) best = &p;
  return best;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Centre error along the line of sight (+ = farther) and across it.
struct Error {
  double along, across;
};
Error error_of(const LocalizedPeach& p, const Eigen::Vector3d& truth) {
  const Eigen::Vector3d e = p.center_camera - truth, ray = truth.normalized();
  return {e.dot(ray), (e - e.dot(ray) * ray).norm()};
}

void print(const char* what, const LocalizedPeach& p, const Eigen::Vector3d& truth) {
  const Eigen::Vector3d e = p.center_camera - truth;
  const double along = e.dot(truth.normalized());
  std::printf(
      "%s: error %.2f mm (along the ray %+.2f, across %.2f), radius %.2f, fit %s, visible "
      "%.2f, %d points, flags",
      what, e.norm(), along, (e - along * truth.normalized()).norm(), p.radius,
      p.silhouette_fit ? "silhouette" : "sphere", p.visible_fraction, p.points);
  for (const auto& f : p.flags) std::printf(" %s", f.c_str());
  std::printf("\n");
}

}  // namespace

TEST_CASE("simulated camera: a single peach from 0.5 to 1.2 m", "[vision][sim][peach]") {
  TofRendererOptions camera_options = SimulatedCameraConfig{}.renderer;
  camera_options.noise = default_noise(true);
  const RangeCalibration range_calibration =
      test_support::fit_range_calibration_on_board_sweep(camera_options, 9002, false).calibration;
  for (const int run : {0, 1, 2}) {
    // 0: no systematic range errors; 1: the default noise; 2: the same, range-corrected.
    const bool systematic = run > 0, corrected = run == 2;
    const TofNoise noise = default_noise(systematic);
    for (double z : {500.0, 700.0, 900.0, 1200.0}) {
      SimScene scene = orchard_scene();
      const Eigen::Vector3d truth(25, -15, z);
      scene.peaches.push_back(peach_at(truth, 32.0));
      std::vector<double> errors, along;
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        Frame frame = capture(scene, seed, noise);
        if (corrected) range_calibration.apply(frame);
        const PeachLocalization l = locate(frame);
        INFO("z = " << z << ", seed " << seed << ", run " << run);
        REQUIRE(l.success);
        REQUIRE(l.peaches.size() == 1);
        const LocalizedPeach& p = l.peaches[0];
        const Error e = error_of(p, truth);
        errors.push_back((p.center_camera - truth).norm());
        along.push_back(e.along);
        CHECK(p.radius == Approx(32.0).margin(2.5));
        CHECK_FALSE(p.occluded);
        CHECK(p.silhouette_fit);
        // The outline fixes the direction; only the range carries the camera's errors.
        CHECK(e.across < 1.0);
        if (run == 1) {
          CHECK(std::abs(e.along) < systematic_bound(noise) + 1.0);
        } else {
          CHECK(std::abs(e.along) < 2.5);
        }
      }
      std::printf(
          "simulated camera, %s: z %4.0f mm, median centre error %.2f mm, median along the ray "
          "%+.2f mm (5 captures)\n",
          corrected    ? "default noise, range-corrected"
          : systematic ? "default noise"
                       : "default noise without the systematic range errors",
          z, median(errors), median(along));
    }
  }
}

TEST_CASE("simulated camera: Table 5 protocol, median centre error <= 2 mm",
          "[vision][sim][peach]") {
  // The paper's peach positions (Table 5), one peach per capture as in the experiment.
  const Eigen::Vector3d truth[] = {{-62.557, 159.054, 872.957},  {-57.891, 162.051, 874.205},
                                   {-44.9571, 167.874, 879.576}, {-38.357, 168.2513, 879.981},
                                   {-30.957, 187.2056, 883.912}, {-48.156, 177.057, 875.954}};
  const double radii[] = {31, 34, 29, 36, 33, 30};
  // The camera's range calibration, fitted once from board captures of the same camera (as an
  // integrator would), different seed from the peach captures.
  TofRendererOptions camera_options = SimulatedCameraConfig{}.renderer;
  camera_options.noise = default_noise(true);
  const RangeCalibration range_calibration =
      test_support::fit_range_calibration_on_board_sweep(camera_options, 9001).calibration;
  double uncorrected_median = 0;
  for (const int run : {0, 1, 2}) {
    // 0: no systematic range errors; 1: the default noise; 2: the same, range-corrected.
    const bool systematic = run > 0, corrected = run == 2;
    const TofNoise noise = default_noise(systematic);
    std::vector<double> errors, along, centroid_offsets;
    for (int i = 0; i < 6; ++i) {
      SimScene scene = orchard_scene();
      scene.peaches.push_back(peach_at(truth[i], radii[i]));
      Frame frame = capture(scene, 100 + i, noise);
      if (corrected) range_calibration.apply(frame);
      const PeachLocalization l = locate(frame);
      REQUIRE(l.peaches.size() == 1);
      const LocalizedPeach& p = l.peaches[0];
      errors.push_back((p.center_camera - truth[i]).norm());
      along.push_back(error_of(p, truth[i]).along);
      centroid_offsets.push_back(truth[i].norm() - p.centroid_camera.norm());
      CHECK(error_of(p, truth[i]).across < 1.0);
    }
    std::printf(
        "simulated camera, Table 5 protocol, %s: median centre error %.2f mm (max %.2f), "
        "median along the ray %+.2f mm; the surface centroid lies %.1f mm nearer the camera "
        "than the centre (median)\n",
        corrected    ? "default noise, range-corrected"
        : systematic ? "default noise"
                     : "default noise without the systematic range errors",
        median(errors), *std::max_element(errors.begin(), errors.end()), median(along),
        median(centroid_offsets));
    // The centroid's bias: 2r/3 of a ~32 mm peach toward the camera, less the eroded rim.
    CHECK(median(centroid_offsets) > 15.0);
    if (run == 1) {
      // Uncorrected, the simulator's amplitude bias and wiggling shift every range by up to
      // their sum, and the centre moves with them.
      uncorrected_median = median(errors);
      CHECK(median(errors) < systematic_bound(noise) + 1.0);
    } else {
      CHECK(median(errors) <= 2.0);
    }
    if (corrected) std::printf("  (uncorrected: median %.2f mm)\n", uncorrected_median);
  }
}

TEST_CASE("simulated camera: a cluster of three touching peaches", "[vision][sim][peach]") {
  SimScene scene = orchard_scene();
  const Eigen::Vector3d centres[] = {{-36, 0, 820}, {34, -8, 830}, {0, 55, 815}};
  const double radii[] = {34, 32, 30};
  for (int i = 0; i < 3; ++i) scene.peaches.push_back(peach_at(centres[i], radii[i]));
  const PeachLocalization l = locate(capture(scene, 7, default_noise(true)));
  REQUIRE(l.peaches.size() == 3);
  int split = 0;
  for (const auto& p : l.peaches)
    split += std::find(p.flags.begin(), p.flags.end(), "split") != p.flags.end();
  CHECK(split >= 2);
  for (int i = 0; i < 3; ++i) {
    const LocalizedPeach* p = nearest(l, centres[i]);
    REQUIRE(p);
    print("cluster", *p, centres[i]);
    CHECK(error_of(*p, centres[i]).across < 1.0);
    CHECK(std::abs(error_of(*p, centres[i]).along) < systematic_bound(TofNoise{}) + 1.0);
    CHECK(p->radius == Approx(radii[i]).margin(2.5));
  }
}

TEST_CASE("simulated camera: a peach behind a leaf is located and flagged occluded",
          "[vision][sim][peach]") {
  SimScene scene = orchard_scene();
  const Eigen::Vector3d truth(0, 0, 800);
  scene.peaches.push_back(peach_at(truth, 35.0));
  Leaf leaf;
  leaf.center_base = {-25, 0, 740};
  leaf.normal = {0, 0, -1};
  leaf.major_axis = {0.3, 1, 0};
  leaf.semi_major_mm = 40;
  leaf.semi_minor_mm = 16;
  scene.leaves.push_back(leaf);
  const PeachLocalization l = locate(capture(scene, 11, default_noise(true)));
  REQUIRE(l.peaches.size() == 1);
  const LocalizedPeach& p = l.peaches[0];
  print("behind a leaf", p, truth);
  CHECK(error_of(p, truth).across < 1.5);
  CHECK(std::abs(error_of(p, truth).along) < systematic_bound(TofNoise{}) + 1.0);
  CHECK(p.occluded);
  CHECK(p.visible_fraction < 0.85);
}

TEST_CASE("simulated camera: the shipped DNN model finds and locates the peaches",
          "[vision][sim][peach][dnn]") {
  DnnPeachDetectorOptions o;
  o.model_path = std::string(HANDEYE_SOURCE_DIR) + "/models/peach_detector.onnx";
  const DnnPeachDetector detector(o);
  SimScene scene = orchard_scene();
  const Eigen::Vector3d centres[] = {{-140, 30, 780}, {120, -40, 860}};
  scene.peaches.push_back(peach_at(centres[0], 33.0));
  scene.peaches.push_back(peach_at(centres[1], 30.0));
  const TofNoise noise = default_noise(true);
  const PeachLocalization l = localize_peaches(capture(scene, 21, noise), detector,
                                               Eigen::Isometry3d::Identity(), std::nullopt);
  REQUIRE(l.success);
  REQUIRE(l.peaches.size() == 2);
  for (const Eigen::Vector3d& c : centres) {
    const LocalizedPeach* p = nearest(l, c);
    REQUIRE(p);
    print("dnn", *p, c);
    // The coarse outline leaves the free sphere fit on the depth points, on their range
    // residuals (sphere_fit.hpp): across the ray as good as the silhouette, along it the
    // simulator's range errors (measured +1.1 and +1.5 mm; radius 31.4 and 27.5 mm: with about
    // 8 mm of range noise per point the curvature of a one-sided cap is loose).
    CHECK_FALSE(p->silhouette_fit);
    CHECK(error_of(*p, c).across < 1.0);
    CHECK(std::abs(error_of(*p, c).along) < systematic_bound(noise) + 1.0);
  }
}
