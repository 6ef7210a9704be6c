#pragma once
// The hand-eye problem of the paper (section 2.2), in the units and pose convention the problem
// document declares. Every length here (touch points, camera points, pose translations) is in
// `format.units.length`; pose angles in `format.units.angle` (rotvec: radians; quaternion: none).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/core/pose.hpp"

namespace handeye {

// A board circle touched with the calibrated TCP: its centre in the robot base frame.
struct TouchPoint {
  int index = 0;  // board circle index (row-major from the origin circle)
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
};

// A circle centre seen in one capture, in the camera frame.
struct CapturePoint {
  int index = 0;
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();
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
