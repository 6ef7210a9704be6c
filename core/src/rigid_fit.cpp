#include "handeye/core/rigid_fit.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "handeye/core/avx2_clone.hpp"

namespace handeye {
namespace {

// Below this det(H) / |H|_F³ (roughly σ_min / σ_max), or for det(H) <= 0, the SVD decides.
constexpr double kPolarMinConditioning = 1e-6;
constexpr int kPolarMaxSteps = 30;
// Warm refinement: at most this many Newton steps; settled when |ω|² is below this (rad²).
constexpr int kWarmMaxSteps = 8;

// R = V·diag(1, 1, det(V Uᵀ))·Uᵀ for H = U A Vᵀ (13-15). For det(H) > 0 that is the orthogonal
// polar factor of Hᵀ, which the scaled Newton iteration X ← (γX + X⁻ᵀ/γ)/2 reaches in a handful
// of 3x3 cofactor steps, several times cheaper than the Jacobi SVD. A reflection (det(H) <= 0),
// a near-singular H (coplanar or collinear points) or a stalled iteration go to the SVD with the
// reflection guard.
Eigen::Matrix3d rotation_from_covariance(const Eigen::Matrix3d& h) {
  const double scale = h.norm();
  if (scale > 0.0 && h.determinant() > kPolarMinConditioning * scale * scale * scale) {
    Eigen::Matrix3d x = h.transpose() / scale;
    for (int step = 0; step < kPolarMaxSteps; ++step) {
      Eigen::Matrix3d cofactor;  // X⁻ᵀ · det(X)
      cofactor.col(0) = x.col(1).cross(x.col(2));
      cofactor.col(1) = x.col(2).cross(x.col(0));
      cofactor.col(2) = x.col(0).cross(x.col(1));
      const double det = x.col(0).dot(cofactor.col(0));
      if (!(det > 0.0)) break;
      const Eigen::Matrix3d inverse_transpose = cofactor * (1.0 / det);
      // Frobenius scaling until close, then plain Newton steps for the last digits. Squared
      // norms and reciprocals: the step is latency-bound on sqrt and division.
      const double change_sq = (x - inverse_transpose).squaredNorm();
      const double gamma =
          change_sq > 1e-4 ? std::sqrt(std::sqrt(inverse_transpose.squaredNorm() / x.squaredNorm()))
                           : 1.0;
      const Eigen::Matrix3d next = 0.5 * (gamma * x + (1.0 / gamma) * inverse_transpose);
      const double moved_sq = (next - x).squaredNorm();
      x = next;
      if (moved_sq < 1e-30) return x;
      if (moved_sq < 1e-16 && step > 0) {
        // Quadratic convergence: one more step brings the error to rounding level.
        cofactor.col(0) = x.col(1).cross(x.col(2));
        cofactor.col(1) = x.col(2).cross(x.col(0));
        cofactor.col(2) = x.col(0).cross(x.col(1));
        return 0.5 * (x + (1.0 / x.col(0).dot(cofactor.col(0))) * cofactor);
      }
    }
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  const Eigen::Vector3d guard(1.0, 1.0, (v * u.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  return v * guard.asDiagonal() * u.transpose();
}

// Newton steps on f(R) = tr(Rᵀ A), A = Hᵀ, from a rotation `r` near the maximum: with
// M = Rᵀ A and R ← R·Q(ω), f ≈ f₀ + ωᵀ g − ωᵀ B ω / 2, g = vee(M − Mᵀ), B = tr(M) I − sym(M), so
// ω = B⁻¹ g; Q(ω) is the Cayley rotation (equal to exp([ω]×) to second order, which keeps the
// convergence quadratic) from the quaternion (1, ω/2). B positive definite at the last step is the
// second-order condition of the maximum over rotations, the same R as the guarded SVD; if it fails
// (a far start, a saddle) or the steps do not settle, false: the cold path decides.
bool refine_rotation(const Eigen::Matrix3d& h, double settled_sq, Eigen::Matrix3d& r) {
  const Eigen::Matrix3d a = h.transpose();
  for (int step = 0; step < kWarmMaxSteps; ++step) {
    const Eigen::Matrix3d m = r.transpose() * a;
    const Eigen::Vector3d g(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
    const double trace = m.trace();
    const double b00 = trace - m(0, 0), b11 = trace - m(1, 1), b22 = trace - m(2, 2);
    const double b01 = -0.5 * (m(0, 1) + m(1, 0)), b02 = -0.5 * (m(0, 2) + m(2, 0)),
                 b12 = -0.5 * (m(1, 2) + m(2, 1));
    // B⁻¹ by cofactors (B symmetric); Sylvester's criterion for positive definiteness.
    const double c00 = b11 * b22 - b12 * b12, c01 = b02 * b12 - b01 * b22,
                 c02 = b01 * b12 - b02 * b11;
    const double det = b00 * c00 + b01 * c01 + b02 * c02;
    const double scale = trace > 0.0 ? trace : 1.0;  // |B| ~ tr(M) near the maximum
    if (!(b00 > 0.0 && b00 * b11 - b01 * b01 > 0.0 &&
          det > kPolarMinConditioning * scale * scale * scale))
      return false;
    const double c11 = b00 * b22 - b02 * b02, c12 = b01 * b02 - b00 * b12,
                 c22 = b00 * b11 - b01 * b01;
    // ω/2 = v / (2 det) with v = adj(B)·g. Q is the rotation of the quaternion (1, ω/2), i.e. of
    // (2 det, v) with squared norm n = 4 det² + |v|²: one division per step (by n) instead of
    // two chained ones (by det, then by 1 + |ω/2|²); the step is latency-bound on them.
    const double vx = c00 * g.x() + c01 * g.y() + c02 * g.z(),
                 vy = c01 * g.x() + c11 * g.y() + c12 * g.z(),
                 vz = c02 * g.x() + c12 * g.y() + c22 * g.z();
    const double w = 2.0 * det;
    const double vxx = vx * vx, vyy = vy * vy, vzz = vz * vz, v_sq = vxx + vyy + vzz;
    const double norm_sq = w * w + v_sq;
    // det² under- or overflowing (absurd coordinate scales): the cold path decides.
    if (!(w * w >= std::numeric_limits<double>::min() &&
          norm_sq < std::numeric_limits<double>::infinity()))
      return false;
    const double s = 2.0 / norm_sq;
    Eigen::Matrix3d q;
    q << 1.0 - s * (vyy + vzz), s * (vx * vy - w * vz), s * (vx * vz + w * vy),  //
        s * (vx * vy + w * vz), 1.0 - s * (vxx + vzz), s * (vy * vz - w * vx),   //
        s * (vx * vz - w * vy), s * (vy * vz + w * vx), 1.0 - s * (vxx + vyy);
    r = r * q;
    // |ω|² = |v|² / det² below settled_sq: the remaining error is of order |ω|².
    if (v_sq < settled_sq * det * det) return true;
  }
  return false;
}

}  // namespace

HANDEYE_AVX2_CLONE RigidFitSums rigid_fit_sums(std::span<const Eigen::Vector3d> camera,
                                               std::span<const Eigen::Vector3d> end,
                                               std::span<const double> weights) {
  RigidFitSums sums;
  if (camera.empty()) return sums;
  sums.camera_origin = camera[0];
  sums.end_origin = end[0];
  // RigidFitSums::add on locals, so that the sums stay in registers across the loop.
  double sum_w = 0.0;
  Eigen::Vector3d sum_camera = Eigen::Vector3d::Zero(), sum_end = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
  const bool unit = weights.empty();
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const double w = unit ? 1.0 : weights[i];
    if (w == 0.0) continue;
    const Eigen::Vector3d c = camera[i] - sums.camera_origin, e = end[i] - sums.end_origin;
    sum_w += w;
    sum_camera += w * c;
    sum_end += w * e;
    sum_outer.noalias() += (w * c) * e.transpose();
  }
  sums.sum_w = sum_w;
  sums.sum_camera = sum_camera;
  sums.sum_end = sum_end;
  sums.sum_outer = sum_outer;
  return sums;
}

HANDEYE_AVX2_CLONE RigidFit fit_rigid_svd(const RigidFitSums& sums, const Eigen::Matrix3d* warm,
                                          double settled_step) {
  RigidFit fit;
  if (!(sums.sum_w > 0.0)) return fit;
  const double inv_w = 1.0 / sums.sum_w;                     // one division, not six
  const Eigen::Vector3d mean_cam = inv_w * sums.sum_camera;  // (8), relative to the origin
  const Eigen::Vector3d mean_end = inv_w * sums.sum_end;     // (9), relative to the origin
  // H = Σ w c eᵀ − W c̄ ēᵀ
  Eigen::Matrix3d h = sums.sum_outer;
  h.noalias() -= sums.sum_w * mean_cam * mean_end.transpose();
  Eigen::Matrix3d r = warm != nullptr ? *warm : Eigen::Matrix3d::Identity();
  if (warm == nullptr || !refine_rotation(h, settled_step * settled_step, r))
    r = rotation_from_covariance(h);
  fit.camera_to_end.linear() = r;
  fit.camera_to_end.translation() =
      (mean_end + sums.end_origin) - r * (mean_cam + sums.camera_origin);  // (16)
  fit.ok = true;
  return fit;
}

RigidFit fit_rigid_svd(std::span<const Eigen::Vector3d> camera,
                       std::span<const Eigen::Vector3d> end, std::span<const double> weights) {
  return fit_rigid_svd(rigid_fit_sums(camera, end, weights));
}

}  // namespace handeye
