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

// The weighted sums a fit needs, the points taken relative to an origin pair (the first
// correspondence) so that large absolute coordinates do not cancel in H. Sums are additive: IRLS
// keeps the sums of its prior weights and adds (w − prior)·point only for the points whose weight
// moved, instead of re-summing every point per iteration.
struct RigidFitSums {
  Eigen::Vector3d camera_origin = Eigen::Vector3d::Zero(), end_origin = Eigen::Vector3d::Zero();
  double sum_w = 0.0;
  Eigen::Vector3d sum_camera = Eigen::Vector3d::Zero(), sum_end = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();  // Σ w c eᵀ (relative points)

  void add(double w, const Eigen::Vector3d& camera, const Eigen::Vector3d& end) {
    const Eigen::Vector3d c = camera - camera_origin, e = end - end_origin;
    sum_w += w;
    sum_camera += w * c;
    sum_end += w * e;
    sum_outer.noalias() += (w * c) * e.transpose();
  }
};

// The sums of `camera`/`end` with `weights` (empty = all 1); zero weights are skipped.
RigidFitSums rigid_fit_sums(std::span<const Eigen::Vector3d> camera,
                            std::span<const Eigen::Vector3d> end, std::span<const double> weights);

// The fit of (6-16) from its sums. `warm` (optional) is a rotation near the answer, e.g. the
// previous IRLS fit: R is then refined from it by Newton steps on tr(Rᵀ Hᵀ) over rotations
// (quadratic convergence, 2-3 steps of a few 3x3 products), accepted only at a verified maximum;
// anything else takes the cold path above. The steps stop after one of less than `settled_step`
// (rad): the rotation's error is then of order its square. At the default that is below
// rounding, the same R as the cold path; IRLS asks less of the fits between its first and its
// last (irls.cpp).
inline constexpr double kExactSettledStep = 1e-9;
RigidFit fit_rigid_svd(const RigidFitSums& sums, const Eigen::Matrix3d* warm = nullptr,
                       double settled_step = kExactSettledStep);

}  // namespace handeye
