#pragma once
// How to solve: the method and its knobs. Defaults are the documented ones (docs/solver.md).
#include <optional>
#include <string_view>

#include "handeye/core/weight_function.hpp"

namespace handeye {

enum class SolverMethod {
  svd,         // one weighted SVD rigid fit, all weights 1 (formulas 6-16)
  danish_svd,  // the paper's IRLS with the Danish weight function (section 3.4), faithful
  huber_svd,   // the same IRLS with Huber weights
  igg1_svd,    // ... IGG-I
  igg3_svd,    // ... IGG-III
  lm,          // Levenberg-Marquardt (Ceres) on rotation + translation, optional robust loss
  danish_dq,   // dual-quaternion rigid fit (Walker et al. 1991) with the Danish re-weighting
  robust,      // default: per-touch-point screening, then Danish IRLS with a robust scale
};

inline constexpr SolverMethod kAllSolverMethods[] = {
    SolverMethod::svd,       SolverMethod::danish_svd, SolverMethod::huber_svd,
    SolverMethod::igg1_svd,  SolverMethod::igg3_svd,   SolverMethod::lm,
    SolverMethod::danish_dq, SolverMethod::robust};

std::string_view to_string(SolverMethod method);  // "svd", "danish-svd", ..., "robust"
std::optional<SolverMethod> parse_solver_method(std::string_view text);

enum class LmLoss { none, huber, cauchy, soft_l1 };
std::string_view to_string(LmLoss loss);
std::optional<LmLoss> parse_lm_loss(std::string_view text);

struct SolverOptions {
  SolverMethod method = SolverMethod::robust;
  int max_iterations = 50;
  // IRLS stops when the transform changes by less than this between iterations: translation
  // change in millimetres plus rotation change in radians.
  double tolerance = 1e-9;
  // Overrides the weight function (and its constants) of the IRLS methods; empty = the method's.
  std::optional<WeightFunction> weight;

  // robust: a touch point is a suspect when its leave-one-touch-point-out offset test exceeds
  // the chi-square(3) quantile at this false-alarm probability.
  double screening_alpha = 1e-4;
  // robust: screening never leaves fewer touch points than this.
  int min_inlier_touch_points = 3;

  // lm: loss on each point's residual norm, and its scale in the problem's length unit
  // (0 = automatic, from a robust scale of the initial residuals).
  LmLoss lm_loss = LmLoss::huber;
  double lm_loss_scale = 0.0;

  // robust: when the problem states its noise (every capture point's covariance and every touch
  // point's σ), finish with the joint refinement of camera_to_end and the touch centres
  // (joint_refinement.hpp). Without the noise stated it never runs.
  bool joint_refinement = true;

  // Re-solve under the other rotation conventions, angle unit and length scalings and warn when
  // one fits far better than the declared one.
  bool check_conventions = true;
};

}  // namespace handeye
