#pragma once
// The hand-eye problem of the paper (section 2.2), in the units and pose convention the problem
// document declares. Every length here (touch points, camera points, pose translations) is in
// `format.units.length`; pose angles in `format.units.angle` (rotvec: radians; quaternion: none).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "handeye/core/pose.hpp"

namespace handeye {

// A board circle touched with the calibrated TCP: its centre in the robot base frame.
struct TouchPoint {
  int index = 0;  // board circle index (row-major from the origin circle)
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  // The touch's standard error per coordinate (length unit), when known (the TCP calibration's
  // residuals, the robot's repeatability): with every capture point's covariance it lets the
  // robust method weigh touches against camera points (docs/solver.md, joint refinement).
  std::optional<double> sigma;
};

// A circle centre seen in one capture, in the camera frame.
struct CapturePoint {
  int index = 0;
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();
  // Covariance of the point's error in the camera frame (length unit squared), when known (the
  // plane lookup gives it).
  std::optional<Eigen::Matrix3d> covariance;
};

// One photograph: the robot pose at capture (the end frame in the base frame, i.e. end_to_base,
// as the controller reports it) and the circle centres it saw.
struct Capture {
  std::string id;
  std::vector<double> pose;  // [x, y, z, rotation...], pose_size(format.rotation) values
  std::vector<CapturePoint> points;
};

struct HandEyeProblem {
  PoseFormat format;
  std::vector<TouchPoint> touch_points;
  std::vector<Capture> captures;
};

}  // namespace handeye
