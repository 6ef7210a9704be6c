#include "handeye/core/hand_eye_solver.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "handeye/core/avx2_clone.hpp"
#include "handeye/core/correspondences.hpp"
#include "handeye/core/irls.hpp"
#include "handeye/core/joint_refinement.hpp"
#include "handeye/core/lm_fit.hpp"
#include "handeye/core/problem_checks.hpp"
#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/small_buffer.hpp"
#include "handeye/core/solver_uncertainty.hpp"
#include "handeye/core/touch_point_screening.hpp"

namespace handeye {
namespace {

// A touch point whose points kept less than this mean weight was down-weighted (a suspect).
constexpr double kSuspectWeight = 0.5;
// lm with lm_loss_scale = 0: the loss scale is this many robust σ of the SVD residuals.
constexpr double kLmAutoScale = 2.5;

struct Solution {
  bool ok = false;
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  std::vector<double> weights;
  int iterations = 0;
  bool converged = false;
  bool iterative = false;    // IRLS-style: not_converged applies
  std::vector<int> flagged;  // touch positions removed by screening
  // The joint refinement's covariance of (δθ, δt) when it ran (it replaces the residual-based
  // uncertainty: it knows the stated noise).
  std::optional<Eigen::Matrix<double, 6, 6>> covariance;
};

WeightFunction method_weight(SolverMethod method) {
  switch (method) {
    case SolverMethod::huber_svd:
      return WeightFunction::standard(WeightKind::huber);
    case SolverMethod::igg1_svd:
      return WeightFunction::standard(WeightKind::igg1);
    case SolverMethod::igg3_svd:
      return WeightFunction::standard(WeightKind::igg3);
    default:
      return WeightFunction::standard(WeightKind::danish);
  }
}

Solution from_irls(IrlsResult&& r) {
  Solution s;
  s.ok = r.ok;
  s.camera_to_end = r.camera_to_end;
  s.weights = std::move(r.weights);
  s.iterations = r.iterations;
  s.converged = r.converged;
  s.iterative = true;
  return s;
}

Solution run_method(const SolverOptions& options, const Correspondences& c) {
  IrlsOptions irls;
  irls.weight = options.weight.value_or(method_weight(options.method));
  irls.max_iterations = options.max_iterations;
  irls.tolerance = options.tolerance;
  switch (options.method) {
    case SolverMethod::svd: {
      Solution s;
      const RigidFit fit = fit_rigid_svd(c.camera, c.end);
      s.ok = fit.ok;
      s.camera_to_end = fit.camera_to_end;  // weights left empty: every weight is 1
      s.iterations = 1;
      s.converged = true;
      return s;
    }
    case SolverMethod::danish_svd:
    case SolverMethod::huber_svd:
    case SolverMethod::igg1_svd:
    case SolverMethod::igg3_svd:
      return from_irls(iterate_reweighted(c.camera, c.end, {}, irls));
    case SolverMethod::danish_dq:
      irls.fit = RigidFitKind::dual_quaternion;
      return from_irls(iterate_reweighted(c.camera, c.end, {}, irls));
    case SolverMethod::lm: {
      Solution s;
      const RigidFit start = fit_rigid_svd(c.camera, c.end);
      if (!start.ok) return s;
      LmFitOptions lm;
      lm.loss = options.lm_loss;
      lm.max_iterations = options.max_iterations;
      lm.loss_scale_mm = options.lm_loss_scale * 1.0;  // caller converted to mm
      if (lm.loss != LmLoss::none && !(lm.loss_scale_mm > 0.0)) {
        std::vector<double> errors(c.size()), scratch;
        for (std::size_t i = 0; i < c.size(); ++i)
          errors[i] = (c.end[i] - start.camera_to_end * c.camera[i]).norm();
        const double sigma = residual_scale(ResidualScale::median, errors, {}, scratch);
        lm.loss_scale_mm = sigma > 0.0 ? kLmAutoScale * sigma : 1.0;
      }
      const LmFitResult r = fit_rigid_lm(c.camera, c.end, start.camera_to_end, lm);
      s.ok = r.ok;
      s.camera_to_end = r.camera_to_end;
      s.weights = r.weights;
      s.iterations = r.iterations;
      s.converged = r.converged;
      return s;
    }
    case SolverMethod::robust: {
      const ScreeningResult screening =
          screen_touch_points(c, options.screening_alpha, options.min_inlier_touch_points);
      std::vector<double> prior(c.size(), 1.0);
      for (std::size_t i = 0; i < c.size(); ++i)
        if (std::find(screening.flagged.begin(), screening.flagged.end(), c.touch[i]) !=
            screening.flagged.end())
          prior[i] = 0.0;
      irls.scale = ResidualScale::median;
      Solution s = from_irls(iterate_reweighted(c.camera, c.end, prior, irls));
      s.flagged = screening.flagged;
      return s;
    }
  }
  return {};
}

Diagnostic make(Severity severity, std::string code, std::string message, std::string field) {
  return {severity, std::move(code), std::move(message), std::move(field)};
}

// Whether the problem states its noise: a covariance on every capture point (also those left out
// for want of a touch point: a lookup states all or none), a σ on every touch point.
bool states_noise(const HandEyeProblem& problem) {
  for (const TouchPoint& t : problem.touch_points)
    if (!t.sigma) return false;
  for (const Capture& capture : problem.captures)
    for (const CapturePoint& p : capture.points)
      if (!p.covariance) return false;
  return true;
}

// robust with the noise stated: the joint refinement (joint_refinement.hpp) from the screened
// IRLS solution. The correspondences follow the problem's capture points in order (the ones
// that have a touch point, as build_correspondences pairs them). A point's weight is its own
// times its touch point's.
void refine_robust(const HandEyeProblem& problem, const TouchPointLookup& touched,
                   const Correspondences& c, Solution& s) {
  const double mm = millimetres_per(problem.format.units.length);
  JointRefinementInput in;
  in.correspondences = &c;
  in.initial = s.camera_to_end;
  in.flagged_touches = s.flagged;
  in.camera_covariance.reserve(c.size());
  for (const Capture& capture : problem.captures)
    for (const CapturePoint& p : capture.points)
      if (touched.find(p.index) >= 0) in.camera_covariance.push_back(mm * mm * *p.covariance);
  for (const TouchPoint& t : problem.touch_points) in.touch_sigma_mm.push_back(mm * *t.sigma);
  const JointRefinement r = refine_jointly(in);
  if (!r.ok) return;  // the IRLS solution stands
  s.camera_to_end = r.camera_to_end;
  s.weights.resize(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    s.weights[i] = r.observation_weights[i] * r.touch_weights[static_cast<std::size_t>(c.touch[i])];
  s.iterations += r.iterations;
  s.converged = s.converged && r.converged;
  s.flagged.clear();  // the refinement's weights decide the suspects
  s.covariance = r.covariance;
}

HANDEYE_AVX2_CLONE void fill_metrics(const HandEyeProblem& problem, const Correspondences& c,
                                     const Solution& s, HandEyeResult& result) {
  const double per_unit = 1.0 / millimetres_per(problem.format.units.length);
  const std::size_t n = c.size();
  result.points.clear();
  result.points.reserve(n);
  double sum = 0.0, sum_sq = 0.0;
  Eigen::Vector3d axis_max = Eigen::Vector3d::Zero(), axis_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  // Per capture then per touch point: the sum and count of one statistic, in one allocation.
  struct SumCount {
    double sum;
    int count;
  };
  // On the stack for the usual handful of captures and touch points; only the entries in use are
  // zeroed (with member initializers all 64 were, each solve).
  const std::size_t entries = problem.captures.size() + c.touch_base.size();
  SmallBuffer<SumCount, 64> per(entries);
  std::fill_n(per.data(), entries, SumCount{0.0, 0});
  SumCount* const per_capture = per.data();
  SumCount* const per_touch = per_capture + problem.captures.size();
  // The uncertainty's sums come from this pass too: it has R·P_cam and the residual anyway.
  const Eigen::Matrix3d rotation = s.camera_to_end.linear();
  const Eigen::Vector3d translation = s.camera_to_end.translation();
  PoseCovarianceSums covariance(rotation * c.camera[0]);  // n >= 3 (check_geometry)
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d rotated = rotation * c.camera[i];
    const Eigen::Vector3d e_mm = c.end[i] - rotated - translation;  // (17)
    const double w = s.weights.empty() ? 1.0 : s.weights[i];
    covariance.add(w, rotated, e_mm);
    const Eigen::Vector3d e = per_unit * e_mm;
    // Constructed in place: the capture id is copied once, not default-built and then assigned.
    const PointResidual& p = result.points.emplace_back(
        problem.captures[static_cast<std::size_t>(c.capture[i])].id,
        c.touch_index[static_cast<std::size_t>(c.touch[i])], e, e.norm(), std::clamp(w, 0.0, 1.0));
    SumCount& pc = per_capture[c.capture[i]];
    pc.sum += p.error;
    ++pc.count;
    SumCount& pt = per_touch[c.touch[i]];
    pt.sum += p.weight;
    ++pt.count;
  }
  // The error statistics in a pass of their own over the stored residuals: in the loop above
  // their nine accumulators pushed the covariance sums out of registers.
  for (const PointResidual& p : result.points) {
    sum += p.error;
    sum_sq += p.error * p.error;
    const Eigen::Vector3d a = p.residual.cwiseAbs();
    axis_max = axis_max.cwiseMax(a);
    axis_min = axis_min.cwiseMin(a);
    axis_sum += a;
  }
  const double dn = static_cast<double>(n);
  result.mean_abs_error = sum / dn;  // (18), as a mean of |e_i|
  result.rms_error = std::sqrt(sum_sq / dn);
  const Eigen::Vector3d axis_mean = axis_sum / dn;
  result.axis_errors.x = {axis_max.x(), axis_min.x(), axis_mean.x()};
  result.axis_errors.y = {axis_max.y(), axis_min.y(), axis_mean.y()};
  result.axis_errors.z = {axis_max.z(), axis_min.z(), axis_mean.z()};
  result.captures.clear();
  result.captures.reserve(problem.captures.size());
  for (std::size_t j = 0; j < problem.captures.size(); ++j)
    if (per_capture[j].count > 0)
      result.captures.push_back(
          {problem.captures[j].id, per_capture[j].sum / per_capture[j].count});

  // Suspects: screened-out touch points, then every touch point that kept little weight.
  std::vector<int>& suspects = result.suspect_touch_points;  // ascending, unique
  suspects.clear();
  for (int k : s.flagged) suspects.push_back(c.touch_index[static_cast<std::size_t>(k)]);
  if (s.iterative || !s.flagged.empty())
    for (std::size_t k = 0; k < c.touch_base.size(); ++k)
      if (per_touch[k].count > 0 && per_touch[k].sum / per_touch[k].count < kSuspectWeight)
        suspects.push_back(c.touch_index[k]);
  std::sort(suspects.begin(), suspects.end());
  suspects.erase(std::unique(suspects.begin(), suspects.end()), suspects.end());

  result.uncertainty = s.covariance ? uncertainty_of(*s.covariance) : covariance.uncertainty();
  result.uncertainty.translation *= per_unit;
  result.uncertainty.translation_norm *= per_unit;
}

}  // namespace

HandEyeResult solve(const SolverOptions& options, const HandEyeProblem& problem) {
  HandEyeResult result;
  result.method = options.method;
  result.format = problem.format;
  result.diagnostics = check_options(options);
  const TouchPointLookup touched(problem.touch_points);  // for the checks and the pairs
  for (Diagnostic& d : check_problem(problem, touched)) result.diagnostics.push_back(std::move(d));
  if (has_error(result.diagnostics)) return result;

  const Correspondences c = build_correspondences(problem, touched);
  for (Diagnostic& d : check_geometry(c)) result.diagnostics.push_back(std::move(d));
  if (has_error(result.diagnostics)) return result;

  SolverOptions mm_options = options;
  mm_options.lm_loss_scale = options.lm_loss_scale * millimetres_per(problem.format.units.length);
  Solution s = run_method(mm_options, c);
  if (s.ok && options.method == SolverMethod::robust && options.joint_refinement &&
      states_noise(problem))
    refine_robust(problem, touched, c, s);
  if (!s.ok) {
    result.diagnostics.push_back(make(Severity::error, "fit_failed",
                                      "the fit had no usable points (every weight became zero); "
                                      "check the data or use method svd",
                                      "solver.method"));
    return result;
  }
  result.success = true;
  result.camera_to_end = s.camera_to_end;
  result.camera_to_end.translation() /= millimetres_per(problem.format.units.length);
  result.iterations = s.iterations;
  result.converged = s.converged;
  fill_metrics(problem, c, s, result);

  if (!s.converged)
    result.diagnostics.push_back(
        make(Severity::warning, "not_converged",
             "the iteration stopped at max_iterations (" + std::to_string(options.max_iterations) +
                 ") before the transform settled; raise solver.max_iterations or check for gross "
                 "errors",
             "solver.max_iterations"));
  if (options.check_conventions) {
    // The declared fit decides: below the floor nothing fits far better, and no re-solve runs.
    const double declared = s.flagged.empty() && options.method == SolverMethod::svd
                                ? result.rms_error * millimetres_per(problem.format.units.length)
                                : plain_fit_rms(c);
    for (Diagnostic& d : check_conventions(problem, declared))
      result.diagnostics.push_back(std::move(d));
  }
  return result;
}

std::string report(const HandEyeResult& r) {
  std::ostringstream out;
  const std::string unit(to_string(r.format.units.length));
  out << std::fixed << std::setprecision(4);
  out << "hand-eye calibration (" << to_string(r.method)
      << "): " << (r.success ? "success" : "FAILED") << "\n";
  if (r.success) {
    const Eigen::Matrix3d& R = r.camera_to_end.linear();
    const Eigen::Vector3d& t = r.camera_to_end.translation();
    out << "camera_to_end (maps camera-frame points into the end frame, " << unit << "):\n";
    for (int i = 0; i < 3; ++i)
      out << "  [" << std::setw(10) << R(i, 0) << " " << std::setw(10) << R(i, 1) << " "
          << std::setw(10) << R(i, 2) << " | " << std::setw(12) << t(i) << "]\n";
    const std::vector<double> pose = transform_to_pose(
        [&] {
          Eigen::Isometry3d mm = r.camera_to_end;
          mm.translation() *= millimetres_per(r.format.units.length);
          return mm;
        }(),
        r.format);
    out << "  as pose (" << to_string(r.format.rotation) << "):";
    for (double v : pose) out << " " << v;
    out << "\n";
    out << "iterations " << r.iterations << (r.converged ? ", converged" : ", NOT converged")
        << "\n";
    out << "mean |e| (18) " << r.mean_abs_error << " " << unit << ", RMS " << r.rms_error << " "
        << unit << ", " << r.points.size() << " points\n";
    auto axis = [&](const char* name, const AxisStats& a) {
      out << "  |E_" << name << "| max " << a.max << " min " << a.min << " mean " << a.mean << " "
          << unit << "\n";
    };
    axis("x", r.axis_errors.x);
    axis("y", r.axis_errors.y);
    axis("z", r.axis_errors.z);
    out << "per capture mean |e|:\n";
    for (const CaptureError& c : r.captures)
      out << "  " << c.capture << ": " << c.mean_abs_error << " " << unit << "\n";
    out << "suspect touch points:";
    if (r.suspect_touch_points.empty()) out << " none";
    for (int k : r.suspect_touch_points) out << " " << k;
    out << "\n";
    if (r.uncertainty.available) {
      const Uncertainty& u = r.uncertainty;
      out << "1-sigma translation (" << unit << ") " << u.translation.x() << " "
          << u.translation.y() << " " << u.translation.z() << " (norm " << u.translation_norm
          << "), rotation (deg) " << u.rotation_deg.x() << " " << u.rotation_deg.y() << " "
          << u.rotation_deg.z() << " (norm " << u.rotation_norm_deg << ")\n";
    } else {
      out << "uncertainty: not available (too few points)\n";
    }
  }
  if (!r.diagnostics.empty()) out << "diagnostics:\n";
  for (const Diagnostic& d : r.diagnostics) {
    out << "  " << to_string(d.severity) << " " << d.code;
    if (!d.field.empty()) out << " at " << d.field;
    out << ": " << d.message << "\n";
  }
  return out.str();
}

}  // namespace handeye
