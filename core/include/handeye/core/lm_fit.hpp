#pragma once
// Levenberg-Marquardt (Ceres) on camera_to_end = (angle-axis rotation, translation), minimizing
// Σ ρ(|P_end − (R·P_cam + T)|²), started from a given transform (the plain SVD fit).
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "handeye/core/solver_options.hpp"

namespace handeye {

struct LmFitOptions {
  LmLoss loss = LmLoss::huber;
  double loss_scale_mm = 1.0;  // the residual norm where ρ leaves the quadratic, mm (> 0)
  int max_iterations = 50;
};

struct LmFitResult {
  bool ok = false;
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  std::vector<double> weights;  // ρ'(|e|²) at the solution: the loss's effective IRLS weight
  int iterations = 0;
  bool converged = false;
};

LmFitResult fit_rigid_lm(std::span<const Eigen::Vector3d> camera,
                         std::span<const Eigen::Vector3d> end, const Eigen::Isometry3d& start,
                         const LmFitOptions& options);

}  // namespace handeye
