#pragma once
// What a solve returns (the result document of docs/documents.md). Every length is in the
// problem's length unit; angles of `uncertainty` in degrees.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "handeye/core/diagnostic.hpp"
#include "handeye/core/pose.hpp"
#include "handeye/core/solver_options.hpp"

namespace handeye {

// One correspondence: touch point `index` seen in capture `capture`. Formula (17):
// residual = P_end - (R·P_cam + T), in the end frame.
struct PointResidual {
  std::string capture;
  int index = 0;
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  double error = 0.0;   // |residual|
  double weight = 1.0;  // final weight in [0, 1]
};

struct AxisStats {
  double max = 0.0, min = 0.0, mean = 0.0;  // of |residual component| (the paper's Table 3)
};

struct AxisErrors {
  AxisStats x, y, z;
};

struct CaptureError {
  std::string capture;
  double mean_abs_error = 0.0;  // mean |e_i| of this capture's points
};

// 1σ of camera_to_end from the residuals and the Jacobian at the solution, assuming independent
// residuals (touch-point errors are shared across captures, so it is a lower bound there).
struct Uncertainty {
  bool available = false;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // per axis, length unit
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // about the end frame's axes
  double translation_norm = 0.0;  // sqrt of the trace of the translation covariance
  double rotation_norm_deg = 0.0;
};

struct HandEyeResult {
  bool success = false;  // false: see the error diagnostics; nothing below them is meaningful
  SolverMethod method = SolverMethod::robust;
  PoseFormat format;  // of the problem; `camera_to_end` is reported in it
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  double mean_abs_error = 0.0;  // ē, formula (18): mean |e_i| over every correspondence
  double rms_error = 0.0;
  AxisErrors axis_errors;
  std::vector<PointResidual> points;
  std::vector<CaptureError> captures;
  std::vector<int> suspect_touch_points;  // touch indices the method down-weighted (Fig. 8)
  Uncertainty uncertainty;
  std::vector<Diagnostic> diagnostics;
};

}  // namespace handeye
