#pragma once
// The cross-product matrix: skew(v) · w = v × w. Used by the rigid-fit Jacobians (left
// perturbation of R), the dual-quaternion fit and the touch-point screening.
#include <Eigen/Core>

namespace handeye {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace handeye
