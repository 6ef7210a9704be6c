#include "handeye/core/tcp_calibration.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace handeye {
namespace {

std::string pose_path(std::size_t j) {
  return "poses[" + std::to_string(j) + "].pose";
}

void add(std::vector<Diagnostic>& out, Severity severity, std::string code, std::string message,
         std::string field) {
  out.push_back({severity, std::move(code), std::move(message), std::move(field)});
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

// Errors a solve cannot start with: options out of range, too few poses, malformed poses.
std::vector<Diagnostic> validate(const TcpOptions& options, const TcpProblem& problem) {
  std::vector<Diagnostic> out;
  if (options.min_poses < 3)
    add(out, Severity::error, "invalid_option",
        "min_poses must be at least 3 (three orientations about two axes are the minimum)",
        "solver.min_poses");
  if (!std::isfinite(options.min_singular_value) || options.min_singular_value < 0)
    add(out, Severity::error, "invalid_option", "min_singular_value must be a finite number >= 0",
        "solver.min_singular_value");
  if (!std::isfinite(options.warn_singular_value) || options.warn_singular_value < 0)
    add(out, Severity::error, "invalid_option", "warn_singular_value must be a finite number >= 0",
        "solver.warn_singular_value");
  const std::size_t minimum = static_cast<std::size_t>(std::max(options.min_poses, 3));
  if (problem.poses.size() < minimum)
    add(out, Severity::error, "too_few_poses",
        "need at least " + std::to_string(minimum) + " touches of the same point, got " +
            std::to_string(problem.poses.size()),
        "poses");
  const std::size_t size = pose_size(problem.format.rotation);
  for (std::size_t j = 0; j < problem.poses.size(); ++j) {
    const std::vector<double>& pose = problem.poses[j].pose;
    if (pose.size() != size) {
      add(out, Severity::error, "pose_size",
          "expected " + std::to_string(size) + " numbers for rotation \"" +
              std::string(to_string(problem.format.rotation)) + "\", got " +
              std::to_string(pose.size()),
          pose_path(j));
      continue;
    }
    bool finite = true;
    for (std::size_t k = 0; k < pose.size(); ++k) {
      if (!std::isfinite(pose[k])) {
        add(out, Severity::error, "non_finite", "must be finite",
            pose_path(j) + "[" + std::to_string(k) + "]");
        finite = false;
      }
    }
    if (finite && problem.format.rotation == RotationConvention::quaternion) {
      const double norm = Eigen::Vector4d(pose[3], pose[4], pose[5], pose[6]).norm();
      if (!(norm > 1e-9))
        add(out, Severity::error, "zero_quaternion", "the quaternion has zero length",
            pose_path(j));
    }
  }
  return out;
}

}  // namespace

TcpResult solve_tcp(const TcpOptions& options, const TcpProblem& problem) {
  TcpResult result;
  result.format = problem.format;
  result.diagnostics = validate(options, problem);
  if (has_error(result.diagnostics)) return result;

  const std::size_t n = problem.poses.size();
  const double mm = millimetres_per(problem.format.units.length);
  std::vector<Eigen::Matrix3d> rotations(n);
  std::vector<Eigen::Vector3d> translations(n);  // millimetres
  Eigen::Matrix3d mean_rotation = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean_translation = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Isometry3d end_to_base = pose_to_transform(problem.poses[j].pose, problem.format);
    rotations[j] = end_to_base.linear();
    translations[j] = end_to_base.translation();
    mean_rotation += rotations[j] / static_cast<double>(n);
    mean_translation += translations[j] / static_cast<double>(n);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      result.rotation_spread_deg =
          std::max(result.rotation_spread_deg,
                   rotation_angle_between(rotations[a], rotations[b]) * 180.0 / std::numbers::pi);

  // q eliminated: M·p = −(t_j − t̄), M = stack(R_j − R̄).
  Eigen::MatrixXd m(3 * n, 3);
  Eigen::VectorXd rhs(3 * n);
  for (std::size_t j = 0; j < n; ++j) {
    m.block<3, 3>(3 * j, 0) = rotations[j] - mean_rotation;
    rhs.segment<3>(3 * j) = -(translations[j] - mean_translation);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinU | Eigen::ComputeThinV);
  result.min_singular_value = svd.singularValues()(2);
  result.noise_gain = result.min_singular_value > 0 ? 1.0 / result.min_singular_value
                                                    : std::numeric_limits<double>::infinity();
  if (!(result.min_singular_value >= options.min_singular_value)) {
    add(result.diagnostics, Severity::error, "rotations_too_similar",
        "the touch orientations are too similar to locate the tool tip: smallest singular value " +
            fixed(result.min_singular_value, 4) + " < " + fixed(options.min_singular_value, 4) +
            " (largest angle between touches " + fixed(result.rotation_spread_deg, 1) +
            "°); tilt the tool by 20-40° about two different axes between touches",
        "poses");
    return result;
  }
  if (result.min_singular_value < options.warn_singular_value)
    add(result.diagnostics, Severity::warning, "weak_rotation_spread",
        "weakly conditioned: a touch error of 1 mm can move the TCP by " +
            fixed(result.noise_gain, 1) +
            " mm; larger tilts about two different axes make it more precise",
        "poses");

  const Eigen::Vector3d p = svd.solve(rhs);
  const Eigen::Vector3d q = mean_rotation * p + mean_translation;
  double sum_squares = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    TcpTouchResidual r;
    r.pose = problem.poses[j].id;
    r.residual = (rotations[j] * p + translations[j] - q) / mm;
    r.error = r.residual.norm();
    sum_squares += r.error * r.error;
    result.max_error = std::max(result.max_error, r.error);
    result.residuals.push_back(std::move(r));
  }
  result.rms_error = std::sqrt(sum_squares / static_cast<double>(n));
  // 3n equations, 6 unknowns.
  const double sigma2 = sum_squares / static_cast<double>(3 * n - 6);
  const Eigen::Matrix3d v = svd.matrixV();
  const Eigen::Vector3d inv_s2 = svd.singularValues().cwiseInverse().cwiseAbs2();
  const Eigen::Matrix3d covariance = v * inv_s2.asDiagonal() * v.transpose();
  result.tcp_sigma = (sigma2 * covariance.diagonal()).cwiseSqrt();
  result.tcp_in_end = p / mm;
  result.point_in_base = q / mm;
  result.success = true;
  return result;
}

std::string report(const TcpResult& result) {
  const std::string unit(to_string(result.format.units.length));
  auto vec = [&](const Eigen::Vector3d& v, int digits) {
    std::string text = "[";  // appended: GCC 12 warns falsely (-Wrestrict) on "[" + string
    text.append(fixed(v.x(), digits)).append(", ").append(fixed(v.y(), digits)).append(", ");
    text.append(fixed(v.z(), digits)).append("] ").append(unit);
    return text;
  };
  std::string text = "TCP four-point calibration: ";
  text += result.success ? "success\n" : "FAILED\n";
  if (result.success) {
    text += "  TCP in the flange frame   " + vec(result.tcp_in_end, 3) + "  (1σ " +
            vec(result.tcp_sigma, 3) + ")\n";
    text += "  touched point, base frame " + vec(result.point_in_base, 3) + "\n";
    text += "  residual RMS " + fixed(result.rms_error, 4) + " " + unit + ", max " +
            fixed(result.max_error, 4) + " " + unit + "\n";
    text += "  conditioning: smallest singular value " + fixed(result.min_singular_value, 3) +
            " (touch error gain " + fixed(result.noise_gain, 2) +
            "), largest tilt between touches " + fixed(result.rotation_spread_deg, 1) + "°\n";
    text += "  touches:\n";
    for (const TcpTouchResidual& r : result.residuals)
      text += "    " + r.pose + "  error " + fixed(r.error, 4) + " " + unit + "  residual " +
              vec(r.residual, 4) + "\n";
  }
  for (const Diagnostic& d : result.diagnostics) {
    text += "  " + std::string(to_string(d.severity)) + " [" + d.code + "]";
    if (!d.field.empty()) text += " " + d.field;
    text += ": " + d.message + "\n";
  }
  return text;
}

}  // namespace handeye
