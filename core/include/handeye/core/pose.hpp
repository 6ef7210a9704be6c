#pragma once
// Robot poses [x, y, z, rotation...] in a declared convention and units, and the rigid
// transforms they stand for. A transform named `a_to_b` maps points from frame a into frame b.
// A robot controller reports its end (flange) pose in the base frame: that pose IS end_to_base.
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "handeye/core/rotation_convention.hpp"
#include "handeye/core/units.hpp"

namespace handeye {

struct PoseFormat {
  RotationConvention rotation = RotationConvention::rz_ry_rx;
  Units units;
};

// 6 for the three-parameter conventions, 7 for a quaternion.
std::size_t pose_size(RotationConvention convention);

// The transform a pose stands for, with its translation in millimetres.
Eigen::Isometry3d pose_to_transform(std::span<const double> pose, const PoseFormat& format);

// The pose of a transform (translation in millimetres) in `format`.
std::vector<double> transform_to_pose(const Eigen::Isometry3d& transform, const PoseFormat& format);

// Formula (1) done right: the robot reports end_to_base, so a base-frame point reaches the end
// frame through its inverse, p_end = end_to_base⁻¹ · p_base.
Eigen::Vector3d base_point_to_end(const Eigen::Isometry3d& end_to_base,
                                  const Eigen::Vector3d& point_base);

// Angle of the rotation between two rotations (radians, in [0, pi]).
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace handeye
