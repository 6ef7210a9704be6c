#include "handeye/core/synthetic_hand_eye.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "handeye/core/pose.hpp"

namespace handeye {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kReferenceDepthMm = 500.0;  // depth at which the camera sigmas are given

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

// A rotation whose z axis is `forward` with a random roll about it.
Eigen::Matrix3d look_along(const Eigen::Vector3d& forward, double roll) {
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d helper =
      std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x0 = (helper - helper.dot(z) * z).normalized();
  const Eigen::Vector3d y0 = z.cross(x0);
  const Eigen::Vector3d x = std::cos(roll) * x0 + std::sin(roll) * y0;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

}  // namespace

SyntheticHandEye make_synthetic_hand_eye(const SyntheticHandEyeSpec& spec) {
  auto fail = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument(field + ": " + why);
  };
  if (const auto problems = spec.board.validate(); !problems.empty()) fail("board", problems[0]);
  if (spec.captures < 1) fail("captures", "must be at least 1");
  if (!(spec.min_distance_mm > 0.0) || !(spec.max_distance_mm >= spec.min_distance_mm))
    fail("min_distance_mm", "need 0 < min_distance_mm <= max_distance_mm");
  if (!(spec.max_tilt_deg >= 0.0 && spec.max_tilt_deg < 80.0))
    fail("max_tilt_deg", "must lie in [0, 80)");
  if (!(spec.camera_sigma_xy_mm >= 0.0) || !(spec.camera_sigma_z_mm >= 0.0) ||
      !(spec.touch_sigma_mm >= 0.0))
    fail("camera_sigma_xy_mm", "noise sigmas must be >= 0");
  const std::vector<int> touched =
      spec.touch_indices.empty() ? spec.board.corner_indices() : spec.touch_indices;
  for (int k : touched)
    if (k < 0 || k >= spec.board.circle_count())
      fail("touch_indices", "circle " + std::to_string(k) + " is not on the board");
  for (const auto& [k, e] : spec.gross_errors_mm)
    if (std::find(touched.begin(), touched.end(), k) == touched.end())
      fail("gross_errors_mm", "circle " + std::to_string(k) + " is not a touched circle");

  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  SyntheticHandEye out;

  if (spec.camera_to_end) {
    out.camera_to_end = *spec.camera_to_end;
  } else {
    out.camera_to_end.linear() = random_rotation(rng);
    Eigen::Vector3d offset(gauss(rng), gauss(rng), gauss(rng));
    out.camera_to_end.translation() = (50.0 + 70.0 * uniform(rng)) * offset.normalized();
  }
  if (spec.board_to_base) {
    out.board_to_base = *spec.board_to_base;
  } else {
    // Printed side up: board z (into the board) points down, base −z.
    out.board_to_base.linear() =
        rotation_x(std::numbers::pi) * rotation_z(0.3 * (uniform(rng) - 0.5));
    out.board_to_base.translation() = Eigen::Vector3d(600.0, 50.0 * (uniform(rng) - 0.5), 20.0);
  }
  const Eigen::Vector2d lo = spec.board.extent_min(), hi = spec.board.extent_max();
  const Eigen::Vector3d centre_board(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
  const Eigen::Vector3d centre_base = out.board_to_base * centre_board;
  const Eigen::Vector3d normal_base = out.board_to_base.linear().col(2);  // the viewing direction

  out.problem.format = spec.format;
  const double per_unit = 1.0 / millimetres_per(spec.format.units.length);
  for (int k : touched) {
    const Eigen::Vector3d truth = out.board_to_base * spec.board.circle_center(k);
    out.touch_truth_mm.push_back(truth);
    Eigen::Vector3d touched_at =
        truth + spec.touch_sigma_mm * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    if (const auto it = spec.gross_errors_mm.find(k); it != spec.gross_errors_mm.end())
      touched_at += it->second;
    std::optional<double> sigma;
    if (spec.state_noise) sigma = per_unit * spec.touch_sigma_mm;
    out.problem.touch_points.push_back({k, per_unit * touched_at, sigma});
  }

  for (int j = 0; j < spec.captures; ++j) {
    // View direction within max_tilt of the board normal, aimed at the board centre.
    const double tilt = spec.max_tilt_deg * kDeg * std::sqrt(uniform(rng));
    const double azimuth = 2.0 * std::numbers::pi * uniform(rng);
    const Eigen::Matrix3d n_frame = look_along(normal_base, 0.0);
    const Eigen::Vector3d view =
        n_frame * Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth),
                                  std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
    const double distance =
        spec.min_distance_mm + (spec.max_distance_mm - spec.min_distance_mm) * uniform(rng);
    Eigen::Isometry3d camera_to_base = Eigen::Isometry3d::Identity();
    camera_to_base.linear() = look_along(view, 2.0 * std::numbers::pi * uniform(rng));
    camera_to_base.translation() = centre_base - distance * view;
    const Eigen::Isometry3d end_to_base = camera_to_base * out.camera_to_end.inverse();
    out.end_to_base.push_back(end_to_base);

    Capture capture;
    capture.id = "c" + std::to_string(j);
    capture.pose = transform_to_pose(end_to_base, spec.format);
    const Eigen::Isometry3d base_to_camera = camera_to_base.inverse();
    for (std::size_t t = 0; t < touched.size(); ++t) {
      const Eigen::Vector3d p = base_to_camera * out.touch_truth_mm[t];
      const double depth = std::max(p.z(), 1.0) / kReferenceDepthMm;
      const Eigen::Vector3d noise(spec.camera_sigma_xy_mm * depth * gauss(rng),
                                  spec.camera_sigma_xy_mm * depth * gauss(rng),
                                  spec.camera_sigma_z_mm * depth * depth * gauss(rng));
      std::optional<Eigen::Matrix3d> covariance;
      if (spec.state_noise)
        covariance =
            per_unit * per_unit *
            Eigen::Vector3d(spec.camera_sigma_xy_mm * depth, spec.camera_sigma_xy_mm * depth,
                            spec.camera_sigma_z_mm * depth * depth)
                .cwiseAbs2()
                .asDiagonal()
                .toDenseMatrix();
      capture.points.push_back({touched[t], per_unit * (p + noise), covariance});
    }
    out.problem.captures.push_back(std::move(capture));
  }
  return out;
}

TransformError transform_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  return {(estimate.translation() - truth.translation()).norm(),
          rotation_angle_between(estimate.linear(), truth.linear()) * 180.0 / std::numbers::pi};
}

}  // namespace handeye
