#include "handeye/core/rotation_convention.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "handeye/core/avx2_clone.hpp"

namespace handeye {
namespace {

// Below this |cos(middle angle)| (or |sin| for Rz*Ry*Rz) the first and last axes align and one
// angle is free; we then report that angle as zero.
constexpr double kGimbalEpsilon = 1e-9;

struct Angles {
  double first, middle, last;
};

// R = Rz(c)·Ry(b)·Rx(a), returns {a, b, c}.
Angles decompose_zyx(const Eigen::Matrix3d& r) {
  const double cb = std::hypot(r(0, 0), r(1, 0));
  const double b = std::atan2(-r(2, 0), cb);
  if (cb < kGimbalEpsilon) return {0.0, b, std::atan2(-r(0, 1), r(1, 1))};
  return {std::atan2(r(2, 1), r(2, 2)), b, std::atan2(r(1, 0), r(0, 0))};
}

// R = Rx(a)·Ry(b)·Rz(c), returns {a, b, c}.
Angles decompose_xyz(const Eigen::Matrix3d& r) {
  const double cb = std::hypot(r(0, 0), r(0, 1));
  const double b = std::atan2(r(0, 2), cb);
  if (cb < kGimbalEpsilon) return {std::atan2(r(2, 1), r(1, 1)), b, 0.0};
  return {std::atan2(-r(1, 2), r(2, 2)), b, std::atan2(-r(0, 1), r(0, 0))};
}

// R = Rz(o)·Ry(a)·Rz(t), returns {o, a, t} with a in [0, pi].
Angles decompose_zyz(const Eigen::Matrix3d& r) {
  const double sa = std::hypot(r(0, 2), r(1, 2));
  const double a = std::atan2(sa, r(2, 2));
  if (sa < kGimbalEpsilon) return {std::atan2(-r(0, 1), r(1, 1)), a, 0.0};
  return {std::atan2(r(1, 2), r(0, 2)), a, std::atan2(r(2, 1), -r(2, 0))};
}

constexpr int kX = 0, kY = 1, kZ = 2;

// r·R_axis(θ) in place from cos θ and sin θ: only the two columns orthogonal to the axis change,
// col_i' = c·col_i + s·col_j, col_j' = c·col_j − s·col_i with (i, j) the cyclic successors of
// the axis (12 flops where a 3x3 product takes 45).
template <int kAxis>
[[gnu::always_inline]] inline void rotate_columns(Eigen::Matrix3d& r, SinCos sc) {
  constexpr int i = (kAxis + 1) % 3, j = (kAxis + 2) % 3;
  const Eigen::Vector3d ci = r.col(i), cj = r.col(j);
  r.col(i) = sc.cos * ci + sc.sin * cj;
  r.col(j) = sc.cos * cj - sc.sin * ci;
}

// R = R_first(a)·R_middle(b)·R_last(c), axes 0 = x, 1 = y, 2 = z, angles in `unit`.
template <int kFirst, int kMiddle, int kLast>
Eigen::Matrix3d euler_product(AngleUnit unit, double a, double b, double c) {
  const std::array<SinCos, 3> sc = unit == AngleUnit::degree
                                       ? sin_cos_degrees(std::array<double, 3>{a, b, c})
                                       : std::array<SinCos, 3>{SinCos{std::sin(a), std::cos(a)},
                                                               SinCos{std::sin(b), std::cos(b)},
                                                               SinCos{std::sin(c), std::cos(c)}};
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  rotate_columns<kFirst>(r, sc[0]);
  rotate_columns<kMiddle>(r, sc[1]);
  rotate_columns<kLast>(r, sc[2]);
  return r;
}

// Below this |x| (degrees) the reduction is exact; beyond it, and for non-finite x, libm.
constexpr double kReducibleDegrees = 1e9;

// sin and cos of r, x = r + 90°·k reduced exactly, for T = double or a vector of doubles (GCC's
// vector extension): lane by lane the same operations, so the same bits.
template <typename T>
[[gnu::always_inline]] inline void reduced_sin_cos(T degrees, T& k, T& sin_r, T& cos_r) {
  // k = nearest integer to x/90 by the 1.5·2⁵² rounding trick (exact for |x/90| < 2⁵¹); x − 90k
  // is then exact (Sterbenz: 90k lies within [x/2, 2x] whenever k != 0). A product with 1/90, not
  // a division (it starts the latency chain of every pose): its rounding can only move k at a
  // half-integer x/90, where either neighbour leaves |r| <= π/4.
  constexpr double kRound = 6755399441055744.0;
  k = (degrees * (1.0 / 90.0) + kRound) - kRound;
  const T r = (degrees - 90.0 * k) * (std::numbers::pi / 180.0);  // |r| <= π/4 (+ rounding)
  const T r2 = r * r;
  // Taylor series to r¹⁵ and r¹⁶: the first omitted terms are below 5e-17 for |r| <= π/4.
  sin_r =
      r + r * r2 *
              (-1.0 / 6 +
               r2 * (1.0 / 120 +
                     r2 * (-1.0 / 5040 +
                           r2 * (1.0 / 362880 +
                                 r2 * (-1.0 / 39916800 +
                                       r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000.0)))))));
  cos_r =
      1.0 +
      r2 * (-0.5 +
            r2 * (1.0 / 24 +
                  r2 * (-1.0 / 720 +
                        r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                                                  r2 * (1.0 / 479001600 +
                                                        r2 * (-1.0 / 87178291200.0 +
                                                              r2 * (1.0 / 20922789888000.0))))))));
}

// sin and cos of r + qπ/2 from those of r, q = k mod 4 (a vector of them for vectors): odd q
// swaps sine and cosine; the sine is negative for q = 2, 3 and the cosine for q = 1, 2. Selects,
// not branches, so that one text serves a double and the lanes of a vector.
template <typename T, typename Q>
[[gnu::always_inline]] inline void to_quadrant(Q q, T& sin, T& cos) {
  const T s = (q & 1) != 0 ? cos : sin, c = (q & 1) != 0 ? sin : cos;
  sin = (q & 2) != 0 ? -s : s;
  cos = ((q + 1) & 2) != 0 ? -c : c;
}

}  // namespace

HANDEYE_AVX2_CLONE SinCos sin_cos_degrees(double degrees) {
  if (!(std::abs(degrees) <= kReducibleDegrees)) {
    const double radians = degrees * radians_per(AngleUnit::degree);
    return {std::sin(radians), std::cos(radians)};
  }
  double k, sin_r, cos_r;
  reduced_sin_cos(degrees, k, sin_r, cos_r);
  to_quadrant(static_cast<long long>(k) & 3, sin_r, cos_r);  // two's complement: negative k too
  return {sin_r, cos_r};
}

HANDEYE_AVX2_CLONE std::array<SinCos, 3> sin_cos_degrees(const std::array<double, 3>& degrees) {
  if (!(std::abs(degrees[0]) <= kReducibleDegrees && std::abs(degrees[1]) <= kReducibleDegrees &&
        std::abs(degrees[2]) <= kReducibleDegrees))
    return {sin_cos_degrees(degrees[0]), sin_cos_degrees(degrees[1]), sin_cos_degrees(degrees[2])};
  using Lanes = double __attribute__((vector_size(32)));
  using Quadrants = long long __attribute__((vector_size(32)));
  const Lanes x = {degrees[0], degrees[1], degrees[2], 0.0};
  Lanes k, sin_r, cos_r;
  reduced_sin_cos(x, k, sin_r, cos_r);
  to_quadrant(__builtin_convertvector(k, Quadrants) & 3, sin_r, cos_r);
  return {SinCos{sin_r[0], cos_r[0]}, SinCos{sin_r[1], cos_r[1]}, SinCos{sin_r[2], cos_r[2]}};
}

Eigen::Matrix3d rotation_x(double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rotation_y(double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rotation_z(double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::string_view to_string(RotationConvention convention) {
  switch (convention) {
    case RotationConvention::rx_ry_rz:
      return "Rx*Ry*Rz";
    case RotationConvention::rz_ry_rx:
      return "Rz*Ry*Rx";
    case RotationConvention::kuka_abc:
      return "kuka-abc";
    case RotationConvention::rz_ry_rz:
      return "Rz*Ry*Rz";
    case RotationConvention::rotvec:
      return "rotvec";
    case RotationConvention::quaternion:
      return "quaternion";
  }
  return "?";
}

std::optional<RotationConvention> parse_rotation_convention(std::string_view text) {
  for (RotationConvention c : kAllRotationConventions)
    if (to_string(c) == text) return c;
  return std::nullopt;
}

std::size_t rotation_parameter_count(RotationConvention convention) {
  return convention == RotationConvention::quaternion ? 4 : 3;
}

bool uses_angle_unit(RotationConvention convention) {
  return convention != RotationConvention::rotvec && convention != RotationConvention::quaternion;
}

HANDEYE_AVX2_CLONE Eigen::Matrix3d rotation_from_parameters(RotationConvention convention,
                                                            std::span<const double> p,
                                                            AngleUnit unit) {
  switch (convention) {
    case RotationConvention::rx_ry_rz:
      return euler_product<kX, kY, kZ>(unit, p[0], p[1], p[2]);
    case RotationConvention::rz_ry_rx:
      return euler_product<kZ, kY, kX>(unit, p[2], p[1], p[0]);
    case RotationConvention::kuka_abc:
      return euler_product<kZ, kY, kX>(unit, p[0], p[1], p[2]);
    case RotationConvention::rz_ry_rz:
      return euler_product<kZ, kY, kZ>(unit, p[0], p[1], p[2]);
    case RotationConvention::rotvec: {
      const Eigen::Vector3d v(p[0], p[1], p[2]);
      const double angle = v.norm();
      if (angle == 0.0) return Eigen::Matrix3d::Identity();
      return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
    }
    case RotationConvention::quaternion:
      return Eigen::Quaterniond(p[0], p[1], p[2], p[3]).normalized().toRotationMatrix();
  }
  return Eigen::Matrix3d::Identity();
}

std::vector<double> rotation_to_parameters(RotationConvention convention, const Eigen::Matrix3d& r,
                                           AngleUnit unit) {
  const double k = uses_angle_unit(convention) ? 1.0 / radians_per(unit) : 1.0;
  switch (convention) {
    case RotationConvention::rx_ry_rz: {
      const Angles a = decompose_xyz(r);
      return {k * a.first, k * a.middle, k * a.last};
    }
    case RotationConvention::rz_ry_rx: {
      const Angles a = decompose_zyx(r);
      return {k * a.first, k * a.middle, k * a.last};
    }
    case RotationConvention::kuka_abc: {
      const Angles a = decompose_zyx(r);  // R = Rz(A)·Ry(B)·Rx(C): A = yaw, C = roll
      return {k * a.last, k * a.middle, k * a.first};
    }
    case RotationConvention::rz_ry_rz: {
      const Angles a = decompose_zyz(r);
      return {k * a.first, k * a.middle, k * a.last};
    }
    case RotationConvention::rotvec: {
      const Eigen::AngleAxisd aa(r);
      const Eigen::Vector3d v = aa.angle() * aa.axis();
      return {v.x(), v.y(), v.z()};
    }
    case RotationConvention::quaternion: {
      Eigen::Quaterniond q(r);
      if (q.w() < 0) q.coeffs() *= -1.0;  // canonical hemisphere, w >= 0
      return {q.w(), q.x(), q.y(), q.z()};
    }
  }
  return {};
}

}  // namespace handeye
