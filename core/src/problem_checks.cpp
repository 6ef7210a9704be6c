#include "handeye/core/problem_checks.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "handeye/core/covariance.hpp"
#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/small_buffer.hpp"

namespace handeye {
namespace {

// |q| farther than this from 1 is not rounding: the numbers are probably not a quaternion.
constexpr double kQuaternionNormTolerance = 1e-2;
// Points whose second principal spread is below this fraction of the first are collinear.
constexpr double kCollinearRatio = 1e-3;
// Poses closer than this (mm + rad) count as the same pose.
constexpr double kSamePose = 1e-6;

Diagnostic make(Severity severity, std::string code, std::string message, std::string field = {}) {
  return {severity, std::move(code), std::move(message), std::move(field)};
}

std::string fmt(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

bool finite(const Eigen::Vector3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// `field` builds the path only when something is wrong: the clean path allocates nothing and,
// inlined, costs three comparisons.
template <typename Field>
inline void check_finite(const Eigen::Vector3d& v, const Field& field,
                         std::vector<Diagnostic>& out) {
  if (finite(v)) [[likely]]
    return;
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(v[a]))
      out.push_back(make(Severity::error, "non_finite",
                         "value is NaN or infinite; every coordinate must be a finite number",
                         field() + "[" + std::to_string(a) + "]"));
}

// Whether the i-th value of a sequence (get(k) gives the k-th) repeats an earlier one. While the
// values ascend strictly (the usual order of circle indices and capture ids) the previous one
// settles it, with no set and no allocation; from the first value out of order on, `sorted` holds
// every value so far (a sorted vector as a small set, no node per element). Call for i = 0, 1, ...
// with `sorted` empty at i = 0.
template <typename T, typename Get>
bool repeats_earlier(std::vector<T>& sorted, std::size_t i, const Get& get) {
  const T value = get(i);
  if (sorted.empty()) {
    if (i == 0 || get(i - 1) < value) [[likely]]
      return false;
    for (std::size_t k = 0; k < i; ++k) sorted.push_back(get(k));  // ascending so far
  }
  const auto at = std::lower_bound(sorted.begin(), sorted.end(), value);
  if (at != sorted.end() && *at == value) return true;
  sorted.insert(at, value);
  return false;
}

// A stated touch σ: finite and positive.
template <typename Field>
void check_sigma(const std::optional<double>& sigma, const Field& field,
                 std::vector<Diagnostic>& out) {
  if (!sigma || (std::isfinite(*sigma) && *sigma > 0.0)) [[likely]]
    return;
  out.push_back(make(Severity::error, "invalid_sigma",
                     "the touch's standard error must be a finite number greater than 0", field()));
}

// A stated point covariance: finite, symmetric and positive definite.
template <typename Field>
void check_covariance(const std::optional<Eigen::Matrix3d>& covariance, const Field& field,
                      std::vector<Diagnostic>& out) {
  if (!covariance) [[likely]]
    return;
  const std::string_view why = covariance_problem(*covariance);
  if (why == "is not finite")
    out.push_back(make(Severity::error, "non_finite",
                       "value is NaN or infinite; every covariance element must be a finite number",
                       field()));
  else if (!why.empty())
    out.push_back(make(Severity::error, "invalid_covariance",
                       "the covariance must be symmetric and positive definite (a variance in "
                       "every direction)",
                       field()));
}

// The upper triangle of a scatter Σ d dᵀ, in scalars (the compiler kept a 3x3 accumulator in
// memory).
struct Scatter {
  double sxx = 0.0, sxy = 0.0, sxz = 0.0, syy = 0.0, syz = 0.0, szz = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  void add(const Eigen::Vector3d& d) {
    sum += d;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    sxz += d.x() * d.z();
    syy += d.y() * d.y();
    syz += d.y() * d.z();
    szz += d.z() * d.z();
  }
};

// Whether n points with the scatter `s` of their offsets from one of them lie on a line. The
// centred scatter is Σ d dᵀ − (Σ d)(Σ d)ᵀ / n: one pass, no mean first, and with the offsets taken
// from a point of the set large coordinates do not cancel.
bool is_collinear(const Scatter& s, std::size_t n) {
  const Eigen::Vector3d m = s.sum / static_cast<double>(n);
  const double xx = s.sxx - m.x() * s.sum.x(), xy = s.sxy - m.x() * s.sum.y(),
               xz = s.sxz - m.x() * s.sum.z(), yy = s.syy - m.y() * s.sum.y(),
               yz = s.syz - m.y() * s.sum.z(), zz = s.szz - m.z() * s.sum.z();
  Eigen::Matrix3d a;
  a << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  // Fast exact pass: with eigenvalues l0 <= l1 <= l2, the sum of principal 2x2 minors
  // S2 = l0 l1 + l0 l2 + l1 l2 <= 3 l1 l2 and l2 <= trace, so S2 / (3 trace²) <= l1 / l2;
  // clearly above the threshold (factor 2 for rounding) the points are not collinear.
  const double trace = a.trace();
  const double minors = a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1) + a(0, 0) * a(2, 2) -
                        a(0, 2) * a(0, 2) + a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2);
  if (trace > 0.0 && minors > 2.0 * 3.0 * kCollinearRatio * kCollinearRatio * trace * trace)
    return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(a, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d l = eigen.eigenvalues().cwiseMax(0.0);  // ascending
  return l(2) <= 0.0 || std::sqrt(l(1)) <= kCollinearRatio * std::sqrt(l(2));
}

// Whether the camera points or the end points lie on a line: both scatters in one pass (their
// independent sums overlap instead of two passes each waiting on its own chain of additions).
bool either_collinear(const Correspondences& c) {
  Scatter camera, end;
  const Eigen::Vector3d camera_origin = c.camera[0], end_origin = c.end[0];
  for (std::size_t i = 1; i < c.size(); ++i) {
    camera.add(c.camera[i] - camera_origin);
    end.add(c.end[i] - end_origin);
  }
  return is_collinear(camera, c.size()) || is_collinear(end, c.size());
}

}  // namespace

std::vector<Diagnostic> check_options(const SolverOptions& o) {
  std::vector<Diagnostic> out;
  auto bad = [&](const std::string& field, const std::string& why) {
    out.push_back(make(Severity::error, "invalid_option", why, "solver." + field));
  };
  if (o.max_iterations < 1)
    bad("max_iterations", "must be at least 1, got " + std::to_string(o.max_iterations));
  if (!std::isfinite(o.tolerance) || !(o.tolerance > 0.0))
    bad("tolerance", "must be a finite number > 0, got " + fmt(o.tolerance));
  if (!(o.screening_alpha > 0.0 && o.screening_alpha < 1.0))
    bad("screening_alpha", "must lie strictly between 0 and 1, got " + fmt(o.screening_alpha));
  if (o.min_inlier_touch_points < 3)
    bad("min_inlier_touch_points",
        "must be at least 3 (a rigid fit needs three touch points), got " +
            std::to_string(o.min_inlier_touch_points));
  if (!std::isfinite(o.lm_loss_scale) || o.lm_loss_scale < 0.0)
    bad("lm_loss_scale",
        "must be a finite number >= 0 (0 = automatic), got " + fmt(o.lm_loss_scale));
  if (o.weight) {
    const WeightFunction& w = *o.weight;
    if (!std::isfinite(w.k0) || !(w.k0 > 0.0))
      bad("weight.k0", "must be a finite number > 0, got " + fmt(w.k0));
    if ((w.kind == WeightKind::igg1 || w.kind == WeightKind::igg3) &&
        (!std::isfinite(w.k1) || !(w.k1 > w.k0)))
      bad("weight.k1", "must be finite and greater than k0 for " + std::string(to_string(w.kind)) +
                           ", got " + fmt(w.k1));
  }
  return out;
}

std::vector<Diagnostic> check_problem(const HandEyeProblem& problem) {
  return check_problem(problem, TouchPointLookup(problem.touch_points));
}

std::vector<Diagnostic> check_problem(const HandEyeProblem& problem,
                                      const TouchPointLookup& touched) {
  std::vector<Diagnostic> out;
  // `touched` also answers the duplicate question: a later touch point with the index of an
  // earlier one does not find itself.
  for (std::size_t k = 0; k < problem.touch_points.size(); ++k) {
    const TouchPoint& t = problem.touch_points[k];
    const auto field = [k] { return "touch_points[" + std::to_string(k) + "]"; };
    if (touched.find(t.index) != static_cast<int>(k))
      out.push_back(make(Severity::error, "duplicate_touch_point",
                         "circle " + std::to_string(t.index) +
                             " is touched twice; keep one touch point per circle",
                         field() + ".index"));
    check_finite(
        t.base, [&] { return field() + ".base"; }, out);
    check_sigma(
        t.sigma, [&] { return field() + ".sigma"; }, out);
  }
  const std::size_t expected = pose_size(problem.format.rotation);
  std::vector<std::string_view> ids;  // only filled once the ids leave ascending order
  std::vector<int> seen;
  const auto id_of = [&](std::size_t k) { return std::string_view(problem.captures[k].id); };
  for (std::size_t j = 0; j < problem.captures.size(); ++j) {
    const Capture& c = problem.captures[j];
    const auto field = [j] { return "captures[" + std::to_string(j) + "]"; };
    if (repeats_earlier(ids, j, id_of))
      out.push_back(make(Severity::error, "duplicate_capture_id",
                         "capture id '" + c.id + "' is used twice; give every capture its own id",
                         field() + ".id"));
    if (c.pose.size() != expected) {
      out.push_back(make(Severity::error, "wrong_pose_length",
                         "pose has " + std::to_string(c.pose.size()) + " values but " +
                             std::string(to_string(problem.format.rotation)) + " needs " +
                             std::to_string(expected) + " ([x, y, z, rotation...])",
                         field() + ".pose"));
    } else {
      bool finite = true;
      for (std::size_t a = 0; a < c.pose.size(); ++a)
        if (!std::isfinite(c.pose[a])) {
          finite = false;
          out.push_back(make(Severity::error, "non_finite",
                             "value is NaN or infinite; every pose value must be a finite number",
                             field() + ".pose[" + std::to_string(a) + "]"));
        }
      if (finite && problem.format.rotation == RotationConvention::quaternion) {
        const double norm = Eigen::Vector4d(c.pose[3], c.pose[4], c.pose[5], c.pose[6]).norm();
        if (std::abs(norm - 1.0) > kQuaternionNormTolerance)
          out.push_back(make(Severity::error, "non_unit_quaternion",
                             "quaternion [qw, qx, qy, qz] has norm " + fmt(norm) +
                                 ", not 1; check the rotation convention and the value order",
                             field() + ".pose"));
      }
    }
    seen.clear();
    const auto index_of = [&](std::size_t k) { return c.points[k].index; };
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const CapturePoint& p = c.points[i];
      const auto pfield = [&] { return field() + ".points[" + std::to_string(i) + "]"; };
      if (repeats_earlier(seen, i, index_of))
        out.push_back(make(Severity::error, "duplicate_capture_point",
                           "circle " + std::to_string(p.index) + " appears twice in capture '" +
                               c.id + "'; keep one point per circle",
                           pfield() + ".index"));
      check_finite(
          p.camera, [&] { return pfield() + ".camera"; }, out);
      check_covariance(
          p.covariance, [&] { return pfield() + ".covariance"; }, out);
      if (touched.find(p.index) < 0)
        out.push_back(make(Severity::warning, "missing_touch_point",
                           "circle " + std::to_string(p.index) +
                               " was never touched, so this point is left out; touch it or "
                               "drop the point",
                           pfield() + ".index"));
    }
  }
  return out;
}

std::vector<Diagnostic> check_geometry(const Correspondences& c) {
  std::vector<Diagnostic> out;
  if (c.size() < 3) {
    out.push_back(make(Severity::error, "too_few_points",
                       "only " + std::to_string(c.size()) +
                           " capture points match a touch point; a rigid fit needs at least 3 "
                           "non-collinear ones",
                       "captures"));
    return out;
  }
  if (either_collinear(c))
    out.push_back(make(Severity::error, "collinear_points",
                       "the matched points lie on one line, which leaves the rotation about it "
                       "free; touch and capture at least 3 circles that are not in a row",
                       "touch_points"));
  const std::size_t captures = c.end_to_base.size();
  SmallBuffer<char, 64> contributes(captures);  // no heap allocation for the usual few captures
  std::fill_n(contributes.data(), captures, 0);
  for (int j : c.capture) contributes.data()[static_cast<std::size_t>(j)] = 1;
  std::size_t used = 0;  // captures with points
  bool one_pose = true;
  const Eigen::Isometry3d* first = nullptr;
  for (std::size_t j = 0; j < captures; ++j) {
    if (!contributes.data()[j]) continue;
    ++used;
    const Eigen::Isometry3d& e = c.end_to_base[j];
    if (first == nullptr) {
      first = &e;
    } else if ((e.translation() - first->translation()).norm() +
                   (e.linear() - first->linear()).norm() >
               kSamePose) {
      one_pose = false;
    }
  }
  if (one_pose && used > 1)
    out.push_back(make(Severity::warning, "single_pose",
                       "every capture was taken at the same robot pose, so robot pose errors "
                       "are not averaged out; capture from several different poses",
                       "captures"));
  if (used < 5)
    out.push_back(
        make(Severity::info, "few_captures",
             "only " + std::to_string(used) + " captures contribute points; the paper uses 5 to 10",
             "captures"));
  return out;
}

double plain_fit_rms(const Correspondences& c) {
  const RigidFit fit = fit_rigid_svd(c.camera, c.end);
  if (!fit.ok || c.size() == 0) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i)
    sum += (c.end[i] - fit.camera_to_end * c.camera[i]).squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(c.size()));
  return std::isfinite(rms) ? rms : std::numeric_limits<double>::infinity();
}

std::vector<Diagnostic> check_conventions(const HandEyeProblem& problem, double declared_rms_mm) {
  std::vector<Diagnostic> out;
  if (!(declared_rms_mm > kMismatchFloorMm)) return out;
  const TouchPointLookup touched(problem.touch_points);  // one for every re-solve
  const PoseFormat& declared = problem.format;
  const std::string unit(to_string(declared.units.length));
  const double per_unit = 1.0 / millimetres_per(declared.units.length);
  auto describe = [&](const PoseFormat& f) {
    std::string s(to_string(f.rotation));
    if (uses_angle_unit(f.rotation)) s += " in " + std::string(to_string(f.units.angle));
    return s;
  };

  // Rotation conventions of the same pose length, each with both angle units where they apply.
  double best_rms = std::numeric_limits<double>::infinity();
  PoseFormat best = declared;
  for (RotationConvention rc : kAllRotationConventions) {
    if (pose_size(rc) != pose_size(declared.rotation)) continue;
    for (AngleUnit au : {AngleUnit::degree, AngleUnit::radian}) {
      if (!uses_angle_unit(rc) && au != declared.units.angle) continue;
      if (rc == declared.rotation && (au == declared.units.angle || !uses_angle_unit(rc))) continue;
      PoseFormat f = declared;
      f.rotation = rc;
      f.units.angle = au;
      const double rms = plain_fit_rms(build_correspondences(problem, touched, f, 1.0, 1.0));
      if (rms < best_rms) {
        best_rms = rms;
        best = f;
      }
    }
  }
  if (best_rms * kMismatchRatio < declared_rms_mm)
    out.push_back(make(Severity::warning, "rotation_convention_mismatch",
                       "the poses fit far better read as " + describe(best) + " (RMS " +
                           fmt(best_rms * per_unit) + " " + unit + ") than as declared " +
                           describe(declared) + " (RMS " + fmt(declared_rms_mm * per_unit) + " " +
                           unit + "); check format.rotation and format.units.angle",
                       "format.rotation"));

  // Scaling the camera by 1000 fits exactly as well as scaling the robot by 0.001 (the same data
  // in another overall unit), so two re-solves cover the four readings.
  struct Scaling {
    double camera;
    const char* what;
  };
  const Scaling scalings[] = {{1000.0, "camera points x1000 (equally: robot lengths x0.001)"},
                              {0.001, "camera points x0.001 (equally: robot lengths x1000)"}};
  double best_scaled = std::numeric_limits<double>::infinity();
  const Scaling* best_scaling = nullptr;
  for (const Scaling& s : scalings) {
    const double rms =
        plain_fit_rms(build_correspondences(problem, touched, declared, s.camera, 1.0));
    if (rms < best_scaled) {
      best_scaled = rms;
      best_scaling = &s;
    }
  }
  if (best_scaling && best_scaled * kMismatchRatio < declared_rms_mm)
    out.push_back(make(Severity::warning, "length_unit_mismatch",
                       std::string("the data fit far better with ") + best_scaling->what +
                           " (RMS " + fmt(best_scaled * per_unit) + " " + unit +
                           ") than as declared (RMS " + fmt(declared_rms_mm * per_unit) + " " +
                           unit +
                           "); one of them is probably in the other length unit; check "
                           "format.units.length and the camera's output unit",
                       "format.units.length"));
  return out;
}

}  // namespace handeye
