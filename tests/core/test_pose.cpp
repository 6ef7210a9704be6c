// Rotation conventions and poses against independent constructions (Eigen AngleAxis products),
// both angle units, both length units, and formula (1) by round trip.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "handeye/core/pose.hpp"

using namespace handeye;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d aa(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// The convention's definition written out with Eigen's AngleAxis, independent of our code.
Eigen::Matrix3d reference(RotationConvention c, double a, double b, double g) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  switch (c) {
    case RotationConvention::rx_ry_rz:
      return aa(a, X) * aa(b, Y) * aa(g, Z);
    case RotationConvention::rz_ry_rx:
      return aa(g, Z) * aa(b, Y) * aa(a, X);
    case RotationConvention::kuka_abc:
      return aa(a, Z) * aa(b, Y) * aa(g, X);
    case RotationConvention::rz_ry_rz:
      return aa(a, Z) * aa(b, Y) * aa(g, Z);
    default:
      return Eigen::Matrix3d::Identity();
  }
}

}  // namespace

TEST_CASE("Euler conventions match their matrix products in degrees and radians") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-170.0, 170.0);
  for (RotationConvention c : {RotationConvention::rx_ry_rz, RotationConvention::rz_ry_rx,
                               RotationConvention::kuka_abc, RotationConvention::rz_ry_rz}) {
    for (int trial = 0; trial < 200; ++trial) {
      const double a = angle(rng), b = angle(rng) / 2.0, g = angle(rng);
      const Eigen::Matrix3d expected = reference(c, a * kDeg, b * kDeg, g * kDeg);
      const double deg[3] = {a, b, g};
      const double rad[3] = {a * kDeg, b * kDeg, g * kDeg};
      INFO(to_string(c) << " " << a << " " << b << " " << g);
      CHECK((rotation_from_parameters(c, deg, AngleUnit::degree) - expected).norm() < 1e-12);
      CHECK((rotation_from_parameters(c, rad, AngleUnit::radian) - expected).norm() < 1e-12);
      // Decomposition rebuilds the same rotation (angles may take the other branch).
      for (AngleUnit unit : {AngleUnit::degree, AngleUnit::radian}) {
        const std::vector<double> p = rotation_to_parameters(c, expected, unit);
        CHECK((rotation_from_parameters(c, p, unit) - expected).norm() < 1e-10);
      }
    }
  }
}

TEST_CASE("Euler decomposition returns the principal branch angles themselves") {
  const double p[3] = {10.0, -20.0, 30.0};
  for (RotationConvention c :
       {RotationConvention::rx_ry_rz, RotationConvention::rz_ry_rx, RotationConvention::kuka_abc}) {
    const auto back = rotation_to_parameters(c, rotation_from_parameters(c, p, AngleUnit::degree),
                                             AngleUnit::degree);
    for (int i = 0; i < 3; ++i) CHECK(back[i] == Approx(p[i]).margin(1e-9));
  }
  const double oat[3] = {10.0, 20.0, 30.0};
  const auto back = rotation_to_parameters(
      RotationConvention::rz_ry_rz,
      rotation_from_parameters(RotationConvention::rz_ry_rz, oat, AngleUnit::degree),
      AngleUnit::degree);
  for (int i = 0; i < 3; ++i) CHECK(back[i] == Approx(oat[i]).margin(1e-9));
}

TEST_CASE("Euler decomposition survives gimbal lock") {
  for (double b : {90.0, -90.0}) {
    const double p[3] = {25.0, b, -40.0};
    for (RotationConvention c : {RotationConvention::rx_ry_rz, RotationConvention::rz_ry_rx,
                                 RotationConvention::kuka_abc}) {
      const Eigen::Matrix3d r = rotation_from_parameters(c, p, AngleUnit::degree);
      const auto q = rotation_to_parameters(c, r, AngleUnit::degree);
      CHECK((rotation_from_parameters(c, q, AngleUnit::degree) - r).norm() < 1e-9);
    }
  }
  const double p[3] = {25.0, 0.0, -40.0};
  const Eigen::Matrix3d r =
      rotation_from_parameters(RotationConvention::rz_ry_rz, p, AngleUnit::degree);
  const auto q = rotation_to_parameters(RotationConvention::rz_ry_rz, r, AngleUnit::degree);
  CHECK((rotation_from_parameters(RotationConvention::rz_ry_rz, q, AngleUnit::degree) - r).norm() <
        1e-9);
}

TEST_CASE("rotvec is axis times angle in radians, whatever the angle unit") {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const double angle = 2.1;
  const Eigen::Vector3d v = angle * axis;
  const double p[3] = {v.x(), v.y(), v.z()};
  const Eigen::Matrix3d expected = aa(angle, axis);
  CHECK((rotation_from_parameters(RotationConvention::rotvec, p, AngleUnit::degree) - expected)
            .norm() < 1e-12);
  const auto back = rotation_to_parameters(RotationConvention::rotvec, expected, AngleUnit::degree);
  for (int i = 0; i < 3; ++i) CHECK(back[i] == Approx(p[i]).margin(1e-12));
  const double zero[3] = {0, 0, 0};
  CHECK(
      rotation_from_parameters(RotationConvention::rotvec, zero, AngleUnit::radian).isIdentity(0));
}

TEST_CASE("quaternion is scalar first and normalized") {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 1).normalized()));
  const double p[4] = {2 * q.w(), 2 * q.x(), 2 * q.y(), 2 * q.z()};
  CHECK((rotation_from_parameters(RotationConvention::quaternion, p, AngleUnit::degree) -
         q.toRotationMatrix())
            .norm() < 1e-12);
  const auto back = rotation_to_parameters(RotationConvention::quaternion, q.toRotationMatrix(),
                                           AngleUnit::degree);
  CHECK(back[0] == Approx(q.w()));
  CHECK(back[1] == Approx(q.x()));
  CHECK(back[3] == Approx(q.z()));
}

TEST_CASE("conventions round-trip through their names") {
  for (RotationConvention c : kAllRotationConventions)
    CHECK(parse_rotation_convention(to_string(c)) == c);
  CHECK_FALSE(parse_rotation_convention("XYZ").has_value());
  CHECK(pose_size(RotationConvention::quaternion) == 7);
  CHECK(pose_size(RotationConvention::rz_ry_rx) == 6);
}

TEST_CASE("poses carry their length unit into millimetres and back") {
  const double pose_m[6] = {0.1, -0.2, 0.3, 10, 20, 30};
  const PoseFormat metres{RotationConvention::rz_ry_rx, {LengthUnit::metre, AngleUnit::degree}};
  const Eigen::Isometry3d t = pose_to_transform(pose_m, metres);
  CHECK(t.translation().isApprox(Eigen::Vector3d(100, -200, 300)));
  const auto back = transform_to_pose(t, metres);
  for (int i = 0; i < 6; ++i) CHECK(back[i] == Approx(pose_m[i]).margin(1e-12));
}

TEST_CASE("formula (1): a base point reaches the end frame through the pose's inverse") {
  // The flange stands at (400, 100, 300) mm, rotated 90 deg about base z. A point 50 mm in front
  // of the flange along its own x axis is, in the base frame, 50 mm along base y from the flange.
  const double pose[6] = {400, 100, 300, 0, 0, 90};
  const PoseFormat f{RotationConvention::rz_ry_rx, {}};
  const Eigen::Isometry3d end_to_base = pose_to_transform(pose, f);
  const Eigen::Vector3d base(400, 150, 300);
  const Eigen::Vector3d end = base_point_to_end(end_to_base, base);
  CHECK(end.isApprox(Eigen::Vector3d(50, 0, 0), 1e-12));
  // Round trip: the pose maps it back.
  CHECK((end_to_base * end - base).norm() < 1e-12);
  // Building H_b^e straight from the pose (the paper's literal wording) is wrong here.
  CHECK((end_to_base * base - Eigen::Vector3d(50, 0, 0)).norm() > 100.0);
}

TEST_CASE("rotation_angle_between is accurate for tiny and large angles") {
  const Eigen::Matrix3d a = aa(0.3, Eigen::Vector3d::UnitX());
  CHECK(rotation_angle_between(a, a * aa(1e-9, Eigen::Vector3d::UnitY())) ==
        Approx(1e-9).epsilon(1e-6));
  CHECK(rotation_angle_between(a, a * aa(3.0, Eigen::Vector3d::UnitZ())) == Approx(3.0));
}

TEST_CASE("sin_cos_degrees agrees with std::sin and std::cos and is exact at multiples of 90 deg") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> wide(-1080.0, 1080.0), narrow(-46.0, 46.0);
  // The reference std::sin(x·π/180) carries the rounding of its own argument, up to half an
  // ulp of |x|·π/180 (2e-15 at 1080 deg), which the exact reduction in degrees does not: that is
  // the allowance (one such ulp) on top of 5e-16 for the polynomials.
  double worst = 0.0;
  for (int trial = 0; trial < 200000; ++trial) {
    const double x = trial % 2 == 0 ? wide(rng) : narrow(rng);
    const SinCos sc = sin_cos_degrees(x);
    const double allowance = 5e-16 + std::abs(x * kDeg) * std::numeric_limits<double>::epsilon();
    const double off =
        std::max(std::abs(sc.sin - std::sin(x * kDeg)), std::abs(sc.cos - std::cos(x * kDeg)));
    worst = std::max(worst, off / allowance);
    REQUIRE(sc.sin * sc.sin + sc.cos * sc.cos == Approx(1.0).margin(1e-15));
  }
  INFO("largest difference to libm, as a fraction of the allowance: " << worst);
  CHECK(worst <= 1.0);
  for (int k = -8; k <= 8; ++k) {
    const SinCos sc = sin_cos_degrees(90.0 * k);
    const int q = ((k % 4) + 4) % 4;
    CHECK(sc.sin == (q == 1 ? 1.0 : q == 3 ? -1.0 : 0.0));
    CHECK(sc.cos == (q == 0 ? 1.0 : q == 2 ? -1.0 : 0.0));
  }
  // Outside the reduction's range and for non-finite input it is libm's answer.
  CHECK(sin_cos_degrees(3e12).sin == std::sin(3e12 * kDeg));
  CHECK(std::isnan(sin_cos_degrees(std::numeric_limits<double>::quiet_NaN()).cos));
}

TEST_CASE("sin_cos_degrees of three angles gives the bits of three one-angle calls") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> wide(-1080.0, 1080.0);
  std::uniform_int_distribution<int> quadrant(-12, 12), kind(0, 9);
  auto angle = [&] {
    switch (kind(rng)) {
      case 0:
        return 90.0 * quadrant(rng);  // exact 0 and ±1
      case 1:
        return 45.0 + 90.0 * quadrant(rng);  // the rounding of k at a half-integer
      case 2:
        return 3e12;  // beyond the reduction: libm
      default:
        return wide(rng);
    }
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const std::array<double, 3> x = {angle(), angle(), angle()};
    const std::array<SinCos, 3> three = sin_cos_degrees(x);
    for (int a = 0; a < 3; ++a) {
      const SinCos one = sin_cos_degrees(x[static_cast<std::size_t>(a)]);
      INFO(x[static_cast<std::size_t>(a)]);
      REQUIRE(three[static_cast<std::size_t>(a)].sin == one.sin);
      REQUIRE(three[static_cast<std::size_t>(a)].cos == one.cos);
    }
  }
}
