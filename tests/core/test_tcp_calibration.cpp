// TCP four-point calibration against ground truth: poses built from a known tip offset and point,
// a second solver (the full 6-unknown system by QR), Monte-Carlo for the reported 1σ, and the
// documented refusals (too similar rotations, too few poses, NaN).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "handeye/core/tcp_calibration.hpp"

using namespace handeye;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Flange orientations tilted by up to `tilt_deg` about random horizontal axes from a tool
// pointing down, each with its flange position chosen so the tip touches `point_base`.
TcpProblem touching_poses(const Eigen::Vector3d& tcp_in_end, const Eigen::Vector3d& point_base,
                          int count, double tilt_deg, PoseFormat format, std::mt19937& rng,
                          double touch_noise_mm = 0.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Matrix3d down =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  TcpProblem problem;
  problem.format = format;
  for (int j = 0; j < count; ++j) {
    const double azimuth = 2.0 * std::numbers::pi * j / count + 0.3 * u(rng);
    const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0.0);
    Eigen::Isometry3d end_to_base = Eigen::Isometry3d::Identity();
    end_to_base.linear() =
        Eigen::AngleAxisd(tilt_deg * kDeg * (0.6 + 0.4 * std::abs(u(rng))), axis) *
        Eigen::AngleAxisd(0.5 * u(rng), Eigen::Vector3d::UnitZ()) * down;
    end_to_base.translation() =
        point_base - end_to_base.linear() * tcp_in_end +
        touch_noise_mm * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    problem.poses.push_back({"t" + std::to_string(j + 1), transform_to_pose(end_to_base, format)});
  }
  return problem;
}

}  // namespace

TEST_CASE("exact touches give the tip offset and the point, in every convention and unit") {
  std::mt19937 rng(21);
  const Eigen::Vector3d tcp(3.5, -2.0, 182.0), point(612.0, -45.0, 31.0);  // mm
  for (RotationConvention c : kAllRotationConventions) {
    for (LengthUnit length : {LengthUnit::millimetre, LengthUnit::metre}) {
      for (AngleUnit angle : {AngleUnit::degree, AngleUnit::radian}) {
        if (c == RotationConvention::rotvec && angle == AngleUnit::degree) continue;
        INFO(to_string(c) << " " << to_string(length) << " " << to_string(angle));
        const PoseFormat format{c, {length, angle}};
        const TcpResult r = solve_tcp({}, touching_poses(tcp, point, 4, 30.0, format, rng));
        REQUIRE(r.success);
        const double per_mm = 1.0 / millimetres_per(length);
        CHECK((r.tcp_in_end - per_mm * tcp).norm() < 1e-9 * per_mm * 1000);
        CHECK((r.point_in_base - per_mm * point).norm() < 1e-9 * per_mm * 1000);
        CHECK(r.rms_error < 1e-9);
        CHECK(r.residuals.size() == 4);
        CHECK(r.residuals[2].pose == "t3");
        CHECK(r.rotation_spread_deg > 20.0);
      }
    }
  }
}

TEST_CASE("the eliminated system gives the same answer as the full [R_j -I] least squares") {
  std::mt19937 rng(4);
  const PoseFormat format{RotationConvention::rz_ry_rx, {}};
  const TcpProblem problem =
      touching_poses({0.0, 5.0, 150.0}, {500.0, 20.0, 10.0}, 7, 35.0, format, rng, 0.3);
  const TcpResult r = solve_tcp({}, problem);
  REQUIRE(r.success);
  const int n = static_cast<int>(problem.poses.size());
  Eigen::MatrixXd a(3 * n, 6);
  Eigen::VectorXd b(3 * n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Isometry3d t = pose_to_transform(problem.poses[j].pose, format);
    a.block<3, 3>(3 * j, 0) = t.linear();
    a.block<3, 3>(3 * j, 3) = -Eigen::Matrix3d::Identity();
    b.segment<3>(3 * j) = -t.translation();
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  CHECK((r.tcp_in_end - x.head<3>()).norm() < 1e-8);
  CHECK((r.point_in_base - x.tail<3>()).norm() < 1e-8);
  const Eigen::VectorXd residual = a * x - b;
  CHECK(r.rms_error == Approx(std::sqrt(residual.squaredNorm() / n)).epsilon(1e-9));
  double max_error = 0.0;
  for (int j = 0; j < n; ++j) max_error = std::max(max_error, residual.segment<3>(3 * j).norm());
  CHECK(r.max_error == Approx(max_error).epsilon(1e-9));
}

TEST_CASE("the reported 1-sigma of the tip matches its spread over repeated noisy calibrations") {
  std::mt19937 rng(99);
  const Eigen::Vector3d tcp(1.0, 2.0, 200.0), point(450.0, 0.0, 50.0);
  const PoseFormat format{RotationConvention::rx_ry_rz, {}};
  const int trials = 400;
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero(), sum_sigma = Eigen::Vector3d::Zero();
  for (int k = 0; k < trials; ++k) {
    const TcpResult r = solve_tcp({}, touching_poses(tcp, point, 6, 30.0, format, rng, 0.2));
    REQUIRE(r.success);
    sum_sq += (r.tcp_in_end - tcp).cwiseAbs2();
    sum_sigma += r.tcp_sigma;
  }
  const Eigen::Vector3d empirical = (sum_sq / trials).cwiseSqrt();
  const Eigen::Vector3d reported = sum_sigma / trials;
  INFO("empirical " << empirical.transpose() << " reported " << reported.transpose());
  for (int i = 0; i < 3; ++i) {
    CHECK(reported[i] > 0.75 * empirical[i]);
    CHECK(reported[i] < 1.33 * empirical[i]);
  }
}

TEST_CASE("rotations too similar to locate the tip are refused") {
  std::mt19937 rng(8);
  const PoseFormat format{RotationConvention::rz_ry_rx, {}};
  // Tilts of about 1°: σ_min ≈ 2·sin(0.5°)·... far below 0.1.
  TcpResult r = solve_tcp({}, touching_poses({0, 0, 150}, {500, 0, 0}, 5, 1.0, format, rng));
  CHECK_FALSE(r.success);
  REQUIRE_FALSE(r.diagnostics.empty());
  CHECK(r.diagnostics[0].code == "rotations_too_similar");
  CHECK(r.diagnostics[0].field == "poses");
  CHECK(r.min_singular_value < 0.1);

  // Large rotations, but all about the one vertical axis: the tip's height along that axis is
  // undetermined (R_j − R̄ is singular along it), however many touches.
  TcpProblem spin;
  spin.format = format;
  for (int j = 0; j < 6; ++j)
    spin.poses.push_back({"s" + std::to_string(j), {500, 0, 300, 180, 0, 60.0 * j}});
  r = solve_tcp({}, spin);
  CHECK_FALSE(r.success);
  CHECK(r.diagnostics[0].code == "rotations_too_similar");
  CHECK(r.min_singular_value < 1e-9);

  // Moderate tilts pass with a warning below warn_singular_value.
  r = solve_tcp({}, touching_poses({0, 0, 150}, {500, 0, 0}, 4, 8.0, format, rng));
  REQUIRE(r.success);
  CHECK(r.min_singular_value < 0.3);
  REQUIRE_FALSE(r.diagnostics.empty());
  CHECK(r.diagnostics[0].code == "weak_rotation_spread");
  CHECK(r.diagnostics[0].severity == Severity::warning);
}

TEST_CASE("bad TCP input is an error naming the field") {
  std::mt19937 rng(2);
  const PoseFormat format{RotationConvention::rz_ry_rx, {}};
  TcpProblem problem = touching_poses({0, 0, 150}, {500, 0, 0}, 4, 30.0, format, rng);

  TcpProblem few = problem;
  few.poses.pop_back();
  TcpResult r = solve_tcp({}, few);
  CHECK_FALSE(r.success);
  CHECK(r.diagnostics[0].code == "too_few_poses");
  CHECK(r.diagnostics[0].field == "poses");

  TcpProblem nan = problem;
  nan.poses[1].pose[3] = std::nan("");
  r = solve_tcp({}, nan);
  CHECK_FALSE(r.success);
  CHECK(r.diagnostics[0].code == "non_finite");
  CHECK(r.diagnostics[0].field == "poses[1].pose[3]");

  TcpProblem short_pose = problem;
  short_pose.poses[2].pose.pop_back();
  r = solve_tcp({}, short_pose);
  CHECK_FALSE(r.success);
  CHECK(r.diagnostics[0].field == "poses[2].pose");

  TcpOptions options;
  options.min_poses = 2;
  r = solve_tcp(options, problem);
  CHECK_FALSE(r.success);
  CHECK(r.diagnostics[0].field == "solver.min_poses");

  CHECK(report(solve_tcp({}, problem)).find("success") != std::string::npos);
  CHECK(report(r).find("solver.min_poses") != std::string::npos);
}
