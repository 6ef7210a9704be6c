#pragma once
// TCP four-point calibration (Liu et al. 2012, the paper's section 2.2 first step): the robot
// touches one fixed point with the tool tip from >= 4 flange orientations. With end_to_base
// (R_j, t_j) of touch j, the tip offset p in the flange (end) frame and the point q in the base
// frame satisfy R_j·p + t_j = q, i.e. the linear least squares
//     [R_j  −I] [p; q] = −t_j,   j = 1..n.
// Eliminating q (= R̄·p + t̄, the means) leaves M·p = −(t_j − t̄) stacked, M = stack(R_j − R̄).
// The smallest singular value of M is the conditioning: a touch error of σ (per axis) moves p by
// up to σ / σ_min(M), so rotations too similar (σ_min below `min_singular_value`) are an error.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/core/diagnostic.hpp"
#include "handeye/core/pose.hpp"

namespace handeye {

// One touch: the flange pose the controller reports, i.e. end_to_base.
struct TcpPose {
  std::string id;
  std::vector<double> pose;  // [x, y, z, rotation...] in the problem's format
};

struct TcpProblem {
  PoseFormat format;
  std::vector<TcpPose> poses;
};

struct TcpOptions {
  int min_poses = 4;  // the four-point method; 3 poses about two axes are the bare minimum
  // Error below this σ_min(M): a 1 mm touch error could move the TCP by more than 10 mm.
  // Two touches alone never suffice (R_1 − R_2 is singular along the rotation axis).
  double min_singular_value = 0.1;
  // Warning below this (a 1 mm touch error moves the TCP by more than ~3 mm).
  double warn_singular_value = 0.3;
};

struct TcpTouchResidual {
  std::string pose;                                    // TcpPose::id
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();  // R_j·p + t_j − q, base frame
  double error = 0.0;                                  // |residual|
};

// Lengths in the problem's length unit.
struct TcpResult {
  bool success = false;  // false: see the error diagnostics
  PoseFormat format;
  Eigen::Vector3d tcp_in_end = Eigen::Vector3d::Zero();     // p: the tip in the flange frame
  Eigen::Vector3d point_in_base = Eigen::Vector3d::Zero();  // q: the touched point
  // 1σ of p per axis from the residuals (σ̂² = Σ|r_j|² / (3n − 6)) and (MᵀM)⁻¹.
  Eigen::Vector3d tcp_sigma = Eigen::Vector3d::Zero();
  std::vector<TcpTouchResidual> residuals;
  double rms_error = 0.0;  // sqrt(mean |r_j|²)
  double max_error = 0.0;
  double min_singular_value = 0.0;   // σ_min(M), dimensionless
  double noise_gain = 0.0;           // 1 / σ_min(M): TCP error per unit of touch error
  double rotation_spread_deg = 0.0;  // largest angle between two touch orientations
  std::vector<Diagnostic> diagnostics;
};

// Never throws on bad input: invalid input gives success = false and error diagnostics whose
// `field` is the path in the TCP document ("poses[2].pose[4]", "solver.min_poses").
TcpResult solve_tcp(const TcpOptions& options, const TcpProblem& problem);

// A readable multi-line report: TCP, touched point, residuals, conditioning, diagnostics.
std::string report(const TcpResult& result);

}  // namespace handeye
