#pragma once
// Seeded hand-eye problems of the paper's protocol (section 2.2) with their ground truth: a
// board fixed in the robot base frame, m captures from varied poses 0.5-0.9 m from the board,
// the touched circles (by default the four corners) with touch noise and optional gross errors,
// camera points with anisotropic TOF noise (Z largest, growing with distance). Used by tests,
// benchmarks and the example generator.
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/hand_eye_problem.hpp"

namespace handeye {

struct SyntheticHandEyeSpec {
  std::uint64_t seed = 1;
  BoardSpec board;
  std::vector<int> touch_indices;  // board circles touched; empty = board.corner_indices()
  int captures = 8;                // m
  double min_distance_mm = 500.0;  // camera-to-board-centre distance range
  double max_distance_mm = 900.0;
  double max_tilt_deg = 25.0;  // view direction off the board normal
  // Camera noise 1σ per axis at a depth of 500 mm: x and y grow linearly with depth z, z with z².
  double camera_sigma_xy_mm = 0.3;
  double camera_sigma_z_mm = 1.0;
  double touch_sigma_mm = 0.2;  // 1σ per axis of the TCP touch
  // Put the noise model into the problem: each touch point's σ and each capture point's
  // covariance (diagonal in the camera frame), as a lookup that knows its noise would.
  bool state_noise = false;
  // Gross error added to a touch point's base coordinates, by board circle index, in mm.
  std::map<int, Eigen::Vector3d> gross_errors_mm;
  PoseFormat format;  // of the generated problem (rotation convention, units)
  // Ground truth; empty = drawn from the seed (a camera 50-120 mm off the flange, any rotation).
  std::optional<Eigen::Isometry3d> camera_to_end;  // translation in mm
  std::optional<Eigen::Isometry3d> board_to_base;  // default: board flat 600 mm in front, +x
};

struct SyntheticHandEye {
  HandEyeProblem problem;
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();  // truth, mm
  Eigen::Isometry3d board_to_base = Eigen::Isometry3d::Identity();  // truth, mm
  std::vector<Eigen::Isometry3d> end_to_base;                       // truth per capture, mm
  std::vector<Eigen::Vector3d> touch_truth_mm;  // the exact circle centres in base, mm
};

// Throws std::invalid_argument naming the field when the spec is unusable (e.g. captures < 1,
// an index outside the board, min_distance_mm > max_distance_mm).
SyntheticHandEye make_synthetic_hand_eye(const SyntheticHandEyeSpec& spec);

// Translation error (mm) and rotation error (deg) of an estimate against the truth.
struct TransformError {
  double translation_mm = 0.0;
  double rotation_deg = 0.0;
};
TransformError transform_error(const Eigen::Isometry3d& estimate_mm,
                               const Eigen::Isometry3d& truth_mm);

}  // namespace handeye
