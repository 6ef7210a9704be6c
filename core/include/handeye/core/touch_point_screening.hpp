#pragma once
// Leave-one-touch-point-out screening for gross touch errors (the robust method, docs/solver.md).
// A wrong touch shifts one touch point's base coordinates in every capture, so it is tested per
// touch point: fit camera_to_end X₋ₖ without touch point k, predict k's base position from each
// capture, d_jk = end_to_base_j · X₋ₖ · P_cam,jk − P_base,k, and test the mean offset δ̂_k with
//   T_k = δ̂_kᵀ (Σ_noise + Σ_pred)⁻¹ δ̂_k  ~ χ²(3) when k is clean,
// Σ_noise = (1/m²) Σ_j R_j Σ_cam R_jᵀ (the held-out points' own camera noise, Σ_cam pooled from
// the residuals of the fit without k, rotated into the camera frame, RSS/(3n'−6) scaled), and
// Σ_pred the propagated covariance of X₋ₖ. The largest T_k above the χ²(3) quantile at `alpha`
// is flagged and removed, and the test repeats while more than `min_inliers` remain.
#include <vector>

#include "handeye/core/correspondences.hpp"

namespace handeye {

struct TouchPointTest {
  int touch = 0;  // position in Correspondences::touch_base
  double statistic = 0.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // δ̂_k, base frame, mm
};

struct ScreeningResult {
  std::vector<int> flagged;          // positions in Correspondences::touch_base, in order
  std::vector<TouchPointTest> last;  // the tests of the last round
  double threshold = 0.0;            // χ²(3) quantile used
};

ScreeningResult screen_touch_points(const Correspondences& correspondences, double alpha,
                                    int min_inliers);

// The x with P(χ²(3) > x) = alpha, for alpha in (0, 1).
double chi_square3_quantile(double alpha);

}  // namespace handeye
