#pragma once
// What a TOF integrator does once per camera: board captures over the working range (0.45-1.3 m,
// tilted, the board moved across the image so the darker image corners are sampled too), each
// board pose from its circles, and the range calibration fitted on them (range_calibration.hpp).
#include <cmath>
#include <cstdio>
#include <vector>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/range_calibration.hpp"
#include "handeye/drivers/tof_renderer.hpp"
#include "vision/synthetic_board.hpp"

namespace handeye::test_support {

// The board sweep's frames (board frame = base frame), rendered with `options` and `seed`.
inline std::vector<Frame> board_sweep_frames(drivers::TofRendererOptions options,
                                             std::uint64_t seed) {
  const BoardSpec spec;
  drivers::SimScene scene;
  drivers::BoardPlacement board;
  board.spec = spec;
  scene.board = board;
  options.noise.seed = seed;
  options.render_color = false;
  const drivers::TofRenderer renderer(options, scene);
  std::vector<Frame> frames;
  const double deg = M_PI / 180.0;
  int i = 0;
  for (double distance = 450; distance <= 1300; distance += 50, ++i) {
    // Off-centre shifts (a share of the distance, so the board stays in view) and tilts vary.
    const double sx = (i % 3 - 1) * 0.12 * distance, sy = ((i / 3) % 3 - 1) * 0.08 * distance;
    const Eigen::Isometry3d board_to_camera = synthetic::board_pose(
        spec, distance, (i % 4) * 25 * deg, (i % 3) * 15 * deg, i * 0.7, {sx, sy});
    frames.push_back(renderer.render(board_to_camera.inverse(), static_cast<std::uint64_t>(i)));
  }
  return frames;
}

inline RangeCalibrationFit fit_range_calibration_on_board_sweep(
    const drivers::TofRendererOptions& options, std::uint64_t seed, bool print_report = true) {
  const BoardSpec spec;
  const std::vector<Frame> frames = board_sweep_frames(options, seed);
  std::vector<BoardDetection> detections;
  for (const Frame& f : frames)
    detections.push_back(detect_board(f.intensity, spec, {}, &f.camera));
  std::vector<RangeCalibrationCapture> captures;
  for (std::size_t k = 0; k < frames.size(); ++k) captures.push_back({&frames[k], &detections[k]});
  RangeCalibrationOptions o;
  o.amplitude_falloff_exponent = options.amplitude_falloff_exponent;
  o.amplitude_reference_mm = options.amplitude_reference_distance_mm;
  RangeCalibrationFit fit = fit_range_calibration(captures, spec, o);
  if (print_report) std::printf("board sweep, %s", fit.report().c_str());
  return fit;
}

}  // namespace handeye::test_support
