#pragma once
// Weighted least-squares rigid fit P_end ≈ R·P_cam + T (formulas 6-16): weighted centroids (8, 9),
// H = Σ w P'cam P'endᵀ, H = U A Vᵀ (13), R = V·diag(1, 1, det(V Uᵀ))·Uᵀ, T = P̄end − R·P̄cam (16).
// The diagonal is the reflection guard formula (15) omits: without it coplanar or noisy points
// can give det(R) = −1. For det(H) > 0 and a well-conditioned H, R is the orthogonal polar factor
// of Hᵀ, computed by a scaled Newton iteration (~6 cofactor steps); otherwise a fixed-size 3x3
// Jacobi SVD with the guard. No heap allocation.
#include <Eigen/Geometry>
#include <span>

namespace handeye {

struct RigidFit {
  bool ok = false;  // false when the weights sum to zero (nothing to fit)
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
};

// `weights` may be empty (all 1). Sizes must match (precondition).
RigidFit fit_rigid_svd(std::span<const Eigen::Vector3d> camera,
                       std::span<const Eigen::Vector3d> end, std::span<const double> weights = {});

}  // namespace handeye
