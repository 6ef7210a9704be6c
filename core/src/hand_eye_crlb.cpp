#include "handeye/core/hand_eye_crlb.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <string>

#include "handeye/core/covariance.hpp"
#include "handeye/core/skew.hpp"

namespace handeye {

namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

bool finite(const Eigen::Isometry3d& t) {
  return t.matrix().allFinite();
}

HandEyeCrlb fail(std::string error) {
  HandEyeCrlb r;
  r.error = std::move(error);
  return r;
}

}  // namespace

Eigen::Matrix3d diagonal_covariance(const Eigen::Vector3d& sigma_mm) {
  return sigma_mm.cwiseAbs2().asDiagonal();
}

HandEyeCrlb hand_eye_crlb(const HandEyeCrlbInput& input) {
  if (!finite(input.camera_to_end)) return fail("camera_to_end: not finite");
  for (std::size_t j = 0; j < input.end_to_base.size(); ++j)
    if (!finite(input.end_to_base[j]))
      return fail("end_to_base[" + std::to_string(j) + "]: not finite");
  for (std::size_t k = 0; k < input.touch_base.size(); ++k)
    if (!input.touch_base[k].allFinite())
      return fail("touch_base[" + std::to_string(k) + "]: not finite");
  if (!std::isfinite(input.touch_sigma_mm) || input.touch_sigma_mm < 0.0)
    return fail("touch_sigma_mm: must be finite and >= 0");
  if (input.observations.empty()) return fail("observations: empty");

  const Eigen::Matrix3d r_t = input.camera_to_end.linear().transpose();
  const Eigen::Vector3d t = input.camera_to_end.translation();
  const std::size_t touches = input.touch_base.size();
  const bool nuisance = input.touch_sigma_mm > 0.0;

  Matrix6 info_x = Matrix6::Zero();
  std::vector<Matrix36> f(touches, Matrix36::Zero());                // F_k
  std::vector<Eigen::Matrix3d> g(touches, Eigen::Matrix3d::Zero());  // G_k
  std::vector<bool> seen(touches, false);

  for (std::size_t i = 0; i < input.observations.size(); ++i) {
    const CrlbObservation& o = input.observations[i];
    const std::string field = "observations[" + std::to_string(i) + "]";
    if (o.capture < 0 || static_cast<std::size_t>(o.capture) >= input.end_to_base.size())
      return fail(field + ".capture: " + std::to_string(o.capture) + " is not a capture index");
    if (o.touch < 0 || static_cast<std::size_t>(o.touch) >= touches)
      return fail(field + ".touch: " + std::to_string(o.touch) + " is not a touch index");
    if (const std::string_view why = covariance_problem(o.camera_covariance); !why.empty())
      return fail(field + ".camera_covariance: " + std::string(why));

    const Eigen::Isometry3d& end_to_base = input.end_to_base[o.capture];
    const Eigen::Vector3d p_end = end_to_base.inverse() * input.touch_base[o.touch];
    Matrix36 a;
    a.leftCols<3>() = r_t * skew(p_end - t);
    a.rightCols<3>() = -r_t;
    const Eigen::Matrix3d b = r_t * end_to_base.linear().transpose();
    const Eigen::Matrix3d w = o.camera_covariance.inverse();

    info_x += a.transpose() * w * a;
    f[o.touch] += b.transpose() * w * a;
    g[o.touch] += b.transpose() * w * b;
    seen[o.touch] = true;
  }

  // Schur complement: a touch point's centre is estimated jointly from its own measurement and
  // every capture that saw it; what that costs X is subtracted.
  if (nuisance) {
    const double touch_information = 1.0 / (input.touch_sigma_mm * input.touch_sigma_mm);
    for (std::size_t k = 0; k < touches; ++k) {
      if (!seen[k]) continue;
      const Eigen::Matrix3d gk = g[k] + touch_information * Eigen::Matrix3d::Identity();
      info_x -= f[k].transpose() * gk.ldlt().solve(f[k]);
    }
  }
  info_x = 0.5 * (info_x + info_x.transpose());

  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(info_x);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (!(largest > 0.0) || eig.eigenvalues().minCoeff() <= 1e-12 * largest)
    return fail(
        "observations: the geometry does not determine camera_to_end (singular Fisher "
        "information: too few captures, points or rotations)");

  HandEyeCrlb r;
  r.valid = true;
  r.information = info_x;
  r.covariance = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                 eig.eigenvectors().transpose();
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (int a = 0; a < 3; ++a) {
    r.rotation_sigma_deg[a] = std::sqrt(r.covariance(a, a)) * kDeg;
    r.translation_sigma_mm[a] = std::sqrt(r.covariance(a + 3, a + 3));
  }
  r.rotation_rms_deg = std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) * kDeg;
  r.translation_rms_mm = std::sqrt(r.covariance.bottomRightCorner<3, 3>().trace());
  return r;
}

}  // namespace handeye
