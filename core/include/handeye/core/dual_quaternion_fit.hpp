#pragma once
// Weighted rigid fit P_end ≈ R·P_cam + T with dual quaternions, after Walker, Shao & Volz (1991):
// an independent closed form next to the SVD fit (rigid_fit.hpp). The rotation r is the unit
// eigenvector of the smallest eigenvalue of a 4x4 matrix, the translation follows from the dual
// part. Derivation in docs/solver.md. Fixed-size, no heap allocation.
#include <span>

#include "handeye/core/rigid_fit.hpp"

namespace handeye {

RigidFit fit_rigid_dual_quaternion(std::span<const Eigen::Vector3d> camera,
                                   std::span<const Eigen::Vector3d> end,
                                   std::span<const double> weights = {});

}  // namespace handeye
