#include "handeye/core/touch_point_screening.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/skew.hpp"
#include "handeye/core/solver_uncertainty.hpp"

namespace handeye {
namespace {

double chi_square3_survival(double x) {
  if (x <= 0.0) return 1.0;
  return std::erfc(std::sqrt(x / 2.0)) + std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-x / 2.0);
}

// T_k for touch point k against the fit on `active` without k; false when it cannot be tested.
bool test_touch_point(const Correspondences& c, const std::vector<bool>& active, int k,
                      TouchPointTest& test) {
  const std::size_t n = c.size();
  std::vector<double> w(n, 0.0);
  int fitted = 0, held = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (c.touch[i] == k) ++held;
    if (c.touch[i] != k && active[static_cast<std::size_t>(c.touch[i])]) {
      w[i] = 1.0;
      ++fitted;
    }
  }
  if (held == 0 || fitted < 4) return false;
  const RigidFit fit = fit_rigid_svd(c.camera, c.end, w);
  if (!fit.ok) return false;
  const Eigen::Isometry3d& x = fit.camera_to_end;
  const Eigen::Matrix3d r = x.linear();

  // Camera-frame residual covariance of the fitted points, (3n' − 6) degrees of freedom.
  Eigen::Matrix3d cam_cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    const Eigen::Vector3d e = r.transpose() * (c.end[i] - x * c.camera[i]);
    cam_cov += e * e.transpose();
  }
  cam_cov /= static_cast<double>(fitted) - 2.0;

  Eigen::Matrix<double, 6, 6> pose_cov;
  if (!pose_covariance(c.camera, c.end, w, x, pose_cov)) return false;

  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d noise = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 6> a = Eigen::Matrix<double, 3, 6>::Zero();
  const Eigen::Vector3d& base = c.touch_base[static_cast<std::size_t>(k)];
  for (std::size_t i = 0; i < n; ++i) {
    if (c.touch[i] != k) continue;
    const Eigen::Isometry3d& e2b = c.end_to_base[static_cast<std::size_t>(c.capture[i])];
    const Eigen::Matrix3d rj = e2b.linear() * r;  // camera frame -> base frame
    mean += e2b * (x * c.camera[i]) - base;
    noise += rj * cam_cov * rj.transpose();
    // d = E·X·c − b moves by E_R·(−[R c]× δθ + δt) under the fit's perturbation.
    a.leftCols<3>() -= e2b.linear() * skew(r * c.camera[i]);
    a.rightCols<3>() += e2b.linear();
  }
  const double m = static_cast<double>(held);
  mean /= m;
  noise /= m * m;
  a /= m;
  const Eigen::Matrix3d cov = noise + a * pose_cov * a.transpose();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(cov);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  test.touch = k;
  test.offset = mean;
  test.statistic = mean.dot(ldlt.solve(mean));
  return std::isfinite(test.statistic);
}

}  // namespace

double chi_square3_quantile(double alpha) {
  // Survival decreases monotonically; bisection on [0, 1000] to 1e-12 relative is plenty.
  double lo = 0.0, hi = 1000.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (chi_square3_survival(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ScreeningResult screen_touch_points(const Correspondences& c, double alpha, int min_inliers) {
  ScreeningResult result;
  result.threshold = chi_square3_quantile(alpha);
  const int touch_count = static_cast<int>(c.touch_base.size());
  std::vector<bool> active(static_cast<std::size_t>(touch_count), false);
  for (int t : c.touch) active[static_cast<std::size_t>(t)] = true;
  auto active_count = [&] {
    int count = 0;
    for (bool a : active) count += a ? 1 : 0;
    return count;
  };
  while (active_count() > min_inliers) {
    result.last.clear();
    const TouchPointTest* worst = nullptr;
    for (int k = 0; k < touch_count; ++k) {
      if (!active[static_cast<std::size_t>(k)]) continue;
      TouchPointTest test;
      if (test_touch_point(c, active, k, test)) result.last.push_back(test);
    }
    for (const TouchPointTest& t : result.last)
      if (!worst || t.statistic > worst->statistic) worst = &t;
    if (!worst || worst->statistic <= result.threshold) break;
    result.flagged.push_back(worst->touch);
    active[static_cast<std::size_t>(worst->touch)] = false;
  }
  return result;
}

}  // namespace handeye
