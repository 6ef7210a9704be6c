#pragma once
// The point pairs the solver fits, built from a validated problem: every capture point whose
// index has a touch point gives P_cam (camera frame) and P_end = end_to_base⁻¹ · P_base
// (formula 1, end frame). Everything in millimetres, whatever the document's unit.
#include <Eigen/Geometry>
#include <vector>

#include "handeye/core/hand_eye_problem.hpp"

namespace handeye {

struct Correspondences {
  std::vector<Eigen::Vector3d> camera;  // P_cam, mm
  std::vector<Eigen::Vector3d> end;     // P_end, mm
  std::vector<int> capture;             // index into captures / end_to_base
  std::vector<int> touch;               // index into touch_base / touch_index (not the board index)

  std::vector<Eigen::Isometry3d> end_to_base;  // per capture, translation in mm
  std::vector<Eigen::Vector3d> touch_base;     // per touch point, mm
  std::vector<int> touch_index;                // per touch point, its board circle index

  std::size_t size() const { return camera.size(); }
};

// Board circle index -> position in a problem's touch_points (the first one with that index), or
// −1 when the circle was not touched. A direct table for the usual small non-negative indices
// (one load per lookup, instead of a binary search per capture point), a sorted vector
// otherwise.
class TouchPointLookup {
 public:
  explicit TouchPointLookup(const std::vector<TouchPoint>& touch_points);
  int find(int index) const {
    if (direct_)
      return index >= 0 && static_cast<std::size_t>(index) < table_.size()
                 ? table_[static_cast<std::size_t>(index)]
                 : -1;
    return find_sorted(index);
  }

 private:
  int find_sorted(int index) const;
  bool direct_ = true;
  std::vector<int> table_;  // direct: position by index; otherwise (index, position) pairs
};

// Assumes a problem without error diagnostics (see problem_checks.hpp). `camera_scale` and
// `robot_scale` multiply the camera points and the robot lengths (touch points and pose
// translations) on top of the unit conversion; the unit checks use them. `format` overrides the
// problem's pose format (rotation convention and angle unit) for the convention checks.
// `touched` (optional) is the lookup of problem.touch_points, when the caller has one.
Correspondences build_correspondences(const HandEyeProblem& problem);
Correspondences build_correspondences(const HandEyeProblem& problem,
                                      const TouchPointLookup& touched);
Correspondences build_correspondences(const HandEyeProblem& problem, const PoseFormat& format,
                                      double camera_scale, double robot_scale);
Correspondences build_correspondences(const HandEyeProblem& problem,
                                      const TouchPointLookup& touched, const PoseFormat& format,
                                      double camera_scale, double robot_scale);

}  // namespace handeye
