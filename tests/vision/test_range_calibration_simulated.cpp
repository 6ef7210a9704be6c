// The TOF range calibration (range_calibration.hpp) on frames of the real simulated camera
// (drivers/SimulatedCamera: its own renderer, lens distortion, vignetting, amplitude-dependent
// range bias and wiggling). Fitted the way an integrator would: the board poses from the circles
// in the intensity image only. Scored against the renderer's ground truth (the true board pose),
// on other poses than the fitted ones.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/range_calibration.hpp"
#include "handeye/drivers/simulated_camera.hpp"
#include "handeye/drivers/simulation.hpp"

using namespace handeye;
using namespace handeye::drivers;

namespace {

struct Capture {
  Frame frame;
  Eigen::Isometry3d board_to_camera;  // truth
};

// The taught poses of the default rig, moved `back_mm` back along the optical axis.
std::vector<Capture> capture_taught_poses(const SimulationConfig& config, const TofNoise& noise,
                                          double back_mm) {
  SimulatedCameraConfig camera_config = config.camera;
  camera_config.renderer.noise = noise;
  camera_config.renderer.render_color = false;
  Eigen::Isometry3d end_to_base = Eigen::Isometry3d::Identity();
  SimulatedCamera camera(camera_config, config.scene, [&end_to_base] { return end_to_base; });
  camera.open();
  std::vector<Capture> out;
  for (const auto& pose : config.taught_poses) {
    Eigen::Isometry3d camera_to_base =
        pose_to_transform(pose, config.robot.format) * config.camera.camera_to_end;
    camera_to_base.translation() -= back_mm * camera_to_base.linear().col(2);
    end_to_base = camera_to_base * config.camera.camera_to_end.inverse();
    out.push_back({camera.capture(), camera_to_base.inverse() * config.scene.board->board_to_base});
  }
  return out;
}

struct ErrorStats {
  double rms = 0, mean_light = 0, mean_dark = 0;
  int n = 0;
};

// Range error against the true board pose over the board's sampled pixels (light and dark).
ErrorStats range_error(const std::vector<Capture>& captures, const BoardSpec& spec,
                       const RangeCalibrationOptions& o) {
  ErrorStats s;
  double sum2 = 0, light = 0, dark = 0;
  int nl = 0, nd = 0;
  for (const Capture& c : captures)
    for (const RangeSample& r : collect_range_samples(c.frame, c.board_to_camera, spec, o)) {
      sum2 += r.residual_mm * r.residual_mm;
      (r.dark ? dark : light) += r.residual_mm;
      ++(r.dark ? nd : nl);
    }
  s.n = nl + nd;
  s.rms = std::sqrt(sum2 / s.n);
  s.mean_light = light / nl;
  s.mean_dark = dark / nd;
  return s;
}

}  // namespace

TEST_CASE("range calibration: the simulated camera's systematic range error mostly removed",
          "[vision][sim][range]") {
  const SimulationConfig config = default_simulation();
  const BoardSpec& spec = config.scene.board->spec;
  RangeCalibrationOptions o;
  o.amplitude_falloff_exponent = config.camera.renderer.amplitude_falloff_exponent;
  o.amplitude_reference_mm = config.camera.renderer.amplitude_reference_distance_mm;

  // Fit: the eight taught poses, default noise (what the hand-eye calibration captures).
  TofNoise noise;
  noise.seed = 424242;
  const std::vector<Capture> fit_captures = capture_taught_poses(config, noise, 0.0);
  std::vector<BoardDetection> detections;
  for (const Capture& c : fit_captures)
    detections.push_back(detect_board(c.frame.intensity, spec, {}, &c.frame.camera));
  std::vector<RangeCalibrationCapture> captures;
  for (std::size_t i = 0; i < fit_captures.size(); ++i)
    captures.push_back({&fit_captures[i].frame, &detections[i]});
  const RangeCalibrationFit fit = fit_range_calibration(captures, spec, o);
  std::printf("%s", fit.report().c_str());
  CHECK(fit.captures_used == 8);
  CHECK(fit.dark_samples > 2000);
  CHECK(fit.light_samples > 10000);
  CHECK(fit.binned_rms_after_mm < fit.binned_rms_before_mm);

  // Score: other poses (30 mm farther back), the same systematic terms but no random range
  // noise, so each pixel's error is the systematic one (plus the 1 mm depth quantization, RMS
  // 0.29 mm, which the correction cannot remove).
  TofNoise systematic_only;
  systematic_only.seed = 7;
  systematic_only.sigma_a_mm = systematic_only.sigma_b_mm_per_m2 = 0.0;
  std::vector<Capture> eval = capture_taught_poses(config, systematic_only, 30.0);
  const ErrorStats before = range_error(eval, spec, o);
  int clamped = 0;
  for (Capture& c : eval) clamped += fit.calibration.apply(c.frame).range_clamped;
  const ErrorStats after = range_error(eval, spec, o);
  std::printf(
      "systematic range error on the board, 8 other poses (%d samples): RMS %.2f -> %.2f mm "
      "(factor %.1f); mean light %+.2f -> %+.2f mm, dark %+.2f -> %+.2f mm; %d pixels beyond "
      "the fitted range span\n",
      after.n, before.rms, after.rms, before.rms / after.rms, before.mean_light, after.mean_light,
      before.mean_dark, after.mean_dark, clamped);
  // Measured: RMS 2.71 -> 0.40 mm (factor 6.7; the floor is the quantization's 0.29 mm and the
  // amplitude noise carried into each pixel's correction). The wiggling (2 mm) and the amplitude
  // bias (up to 6 mm on the dark print) are both in the "before"; a factor 4 leaves room for
  // the seed.
  CHECK(before.rms / after.rms > 4.0);
  CHECK(std::abs(after.mean_light) < 0.2);
  CHECK(std::abs(after.mean_dark) < 0.3);
  CHECK(std::abs(before.mean_dark) > 3.0);  // the dark print's bias was there to remove
}
