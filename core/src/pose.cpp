#include "handeye/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace handeye {

std::size_t pose_size(RotationConvention convention) {
  return 3 + rotation_parameter_count(convention);
}

Eigen::Isometry3d pose_to_transform(std::span<const double> pose, const PoseFormat& format) {
  const double mm = millimetres_per(format.units.length);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_from_parameters(format.rotation, pose.subspan(3), format.units.angle);
  t.translation() = mm * Eigen::Vector3d(pose[0], pose[1], pose[2]);
  return t;
}

std::vector<double> transform_to_pose(const Eigen::Isometry3d& transform,
                                      const PoseFormat& format) {
  const double per_mm = 1.0 / millimetres_per(format.units.length);
  std::vector<double> pose = {per_mm * transform.translation().x(),
                              per_mm * transform.translation().y(),
                              per_mm * transform.translation().z()};
  const std::vector<double> r =
      rotation_to_parameters(format.rotation, transform.linear(), format.units.angle);
  pose.insert(pose.end(), r.begin(), r.end());
  return pose;
}

Eigen::Vector3d base_point_to_end(const Eigen::Isometry3d& end_to_base,
                                  const Eigen::Vector3d& point_base) {
  return end_to_base.inverse() * point_base;
}

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  // acos is ill-conditioned near 0; the skew part gives the small angles accurately.
  const Eigen::Matrix3d d = a.transpose() * b;
  const double s =
      0.5 * Eigen::Vector3d(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1)).norm();
  return std::atan2(s, c);
}

}  // namespace handeye
