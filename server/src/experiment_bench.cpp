#include "experiment_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "experiment_captures.hpp"
#include "experiment_svg.hpp"
#include "handeye/core/color_peach_detector.hpp"
#include "handeye/core/hand_eye_crlb.hpp"
#include "handeye/core/hand_eye_ml.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/peach_localization.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

namespace handeye::experiment {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = 180.0 / std::numbers::pi;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string fmt(double v, int precision = 3) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double rms(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}
double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What a row of the tables accumulates over the trials.
struct Acc {
  std::vector<double> ebar, rot_deg, trans_mm, iterations, seconds;
  std::vector<double> ex_max, ex_min, ex_mean, ey_max, ey_min, ey_mean, ez_max, ez_min, ez_mean;
  std::map<int, std::vector<double>> per_touch;  // board index -> mean |e| of its points
  int failures = 0;
  int suspect_hits = 0;   // trials naming exactly the corrupted touch point (Fig. 8)
  int suspect_false = 0;  // trials naming another one
};

// The paper's gross errors (section 4.2), in touch order, mm.
const Eigen::Vector3d kPaperGross[] = {{1, 0, 1}, {-1, 0, 1}, {0, -1, 0}, {1, -1, 0}};

const SolverMethod kTable1[] = {SolverMethod::svd, SolverMethod::lm, SolverMethod::danish_dq,
                                SolverMethod::danish_svd, SolverMethod::robust};
const SolverMethod kTable2[] = {SolverMethod::danish_svd, SolverMethod::huber_svd,
                                SolverMethod::igg1_svd, SolverMethod::igg3_svd};
// robust with joint_refinement off: its rows show what the stated noise buys.
const std::string kRobustIrls = "robust, no joint refinement";
const SolverMethod kFig7[] = {SolverMethod::svd, SolverMethod::lm, SolverMethod::danish_dq,
                              SolverMethod::danish_svd, SolverMethod::robust};

struct Classic {
  const char* name;
  cv::HandEyeCalibrationMethod method;
};
const Classic kClassics[] = {{"opencv-tsai", cv::CALIB_HAND_EYE_TSAI},
                             {"opencv-park", cv::CALIB_HAND_EYE_PARK},
                             {"opencv-horaud", cv::CALIB_HAND_EYE_HORAUD},
                             {"opencv-andreff", cv::CALIB_HAND_EYE_ANDREFF},
                             {"opencv-daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS}};

constexpr int kLookupCount = static_cast<int>(kLookups.size());

std::string key(const std::string& condition, int lookup, const std::string& method) {
  return condition + "|" + lookup_name(lookup) + "|" + method;
}

// Everything one trial measured.
struct Trial {
  std::vector<CaptureMeasurement> close, far;
  RangeCalibrationMeasurement close_range, far_range;  // fitted on each set's own captures
  std::vector<TouchMeasurement> clean;
  std::vector<std::vector<TouchMeasurement>> fig7;  // 1..4 corrupted
  std::vector<TouchMeasurement> fig8;
};

HandEyeProblem make_problem(const drivers::SimulationConfig& config,
                            const std::vector<CaptureMeasurement>& captures,
                            const std::vector<TouchMeasurement>& touches, int lookup,
                            std::size_t capture_count) {
  HandEyeProblem p;
  p.format = config.robot.format;
  // The touch σ: the simulated robot's touch repeatability, what an integrator states for a
  // real arm. The camera covariances are the lookup's own (plane only).
  for (const TouchMeasurement& t : touches)
    p.touch_points.push_back({t.index, t.recorded_mm, config.robot.touch.sigma_mm});
  for (std::size_t j = 0; j < captures.size() && j < capture_count; ++j) {
    const CaptureMeasurement& m = captures[j];
    if (!m.found) continue;
    Capture c;
    c.id = "pose-" + std::to_string(j + 1);
    c.pose = m.pose;
    for (std::size_t k = 0; k < m.points[lookup].size(); ++k)
      if (m.points[lookup][k])
        c.points.push_back({static_cast<int>(k), *m.points[lookup][k], m.covariances[lookup][k]});
    p.captures.push_back(std::move(c));
  }
  return p;
}

// ē (formula 18) of any camera_to_end on the problem's correspondences.
double ebar_of(const HandEyeProblem& p, const drivers::SimulationConfig& config,
               const Eigen::Isometry3d& camera_to_end) {
  std::map<int, Eigen::Vector3d> touch;
  for (const TouchPoint& t : p.touch_points) touch[t.index] = t.base;
  double sum = 0;
  int n = 0;
  for (const Capture& c : p.captures) {
    const Eigen::Isometry3d base_to_end = pose_to_transform(c.pose, config.robot.format).inverse();
    for (const CapturePoint& q : c.points) {
      const auto it = touch.find(q.index);
      if (it == touch.end()) continue;
      sum += (base_to_end * it->second - camera_to_end * q.camera).norm();
      ++n;
    }
  }
  return n ? sum / n : std::nan("");
}

void score(Acc& acc, const HandEyeResult& r, const Eigen::Isometry3d& truth, double seconds) {
  if (!r.success) {
    ++acc.failures;
    return;
  }
  const TransformError e = transform_error(r.camera_to_end, truth);
  acc.ebar.push_back(r.mean_abs_error);
  acc.rot_deg.push_back(e.rotation_deg);
  acc.trans_mm.push_back(e.translation_mm);
  acc.iterations.push_back(r.iterations);
  acc.seconds.push_back(seconds);
  const AxisErrors& a = r.axis_errors;
  acc.ex_max.push_back(a.x.max), acc.ex_min.push_back(a.x.min), acc.ex_mean.push_back(a.x.mean);
  acc.ey_max.push_back(a.y.max), acc.ey_min.push_back(a.y.min), acc.ey_mean.push_back(a.y.mean);
  acc.ez_max.push_back(a.z.max), acc.ez_min.push_back(a.z.min), acc.ez_mean.push_back(a.z.mean);
  std::map<int, std::pair<double, int>> per;
  for (const PointResidual& q : r.points) {
    per[q.index].first += q.error;
    ++per[q.index].second;
  }
  for (const auto& [k, s] : per) acc.per_touch[k].push_back(s.first / s.second);
}

void score_transform(Acc& acc, const Eigen::Isometry3d& x, const Eigen::Isometry3d& truth,
                     double ebar, double seconds) {
  const TransformError e = transform_error(x, truth);
  acc.ebar.push_back(ebar);
  acc.rot_deg.push_back(e.rotation_deg);
  acc.trans_mm.push_back(e.translation_mm);
  acc.seconds.push_back(seconds);
}

// OpenCV's AX = XB on the same captures: board_to_camera from solvePnP on the detected centres.
bool classic_hand_eye(const drivers::SimulationConfig& config,
                      const std::vector<CaptureMeasurement>& captures,
                      cv::HandEyeCalibrationMethod method, Eigen::Isometry3d& camera_to_end) {
  const BoardSpec& spec = config.scene.board->spec;
  const CameraModel& cam = config.camera.renderer.camera;
  const cv::Mat k = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << cam.k1, cam.k2, cam.p1, cam.p2, cam.k3);
  std::vector<cv::Mat> r_g2b, t_g2b, r_t2c, t_t2c;
  for (const CaptureMeasurement& m : captures) {
    if (!m.found) continue;
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (int i = 0; i < spec.circle_count(); ++i) {
      const Eigen::Vector3d o = spec.circle_center(i);
      object.emplace_back(o.x(), o.y(), o.z());
      image.emplace_back(m.pixels[i].x(), m.pixels[i].y());
    }
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object, image, k, dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) continue;
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    r_t2c.push_back(r);
    t_t2c.push_back(tvec);
    // gripper2base is the robot's end pose: end_to_base (mm, like the board model).
    cv::Mat rg(3, 3, CV_64F), tg(3, 1, CV_64F);
    for (int a = 0; a < 3; ++a) {
      tg.at<double>(a) = m.end_to_base.translation()[a];
      for (int b = 0; b < 3; ++b) rg.at<double>(a, b) = m.end_to_base.linear()(a, b);
    }
    r_g2b.push_back(rg);
    t_g2b.push_back(tg);
  }
  if (r_g2b.size() < 3) return false;
  cv::Mat r_c2g, t_c2g;
  cv::calibrateHandEye(r_g2b, t_g2b, r_t2c, t_t2c, r_c2g, t_c2g, method);
  if (r_c2g.empty()) return false;
  camera_to_end = Eigen::Isometry3d::Identity();
  for (int a = 0; a < 3; ++a) {
    camera_to_end.translation()[a] = t_c2g.at<double>(a);
    for (int b = 0; b < 3; ++b) camera_to_end.linear()(a, b) = r_c2g.at<double>(a, b);
  }
  return camera_to_end.matrix().allFinite();
}

// Per-axis error statistics of the looked-up centres against the truth, for one pose of one set
// and one lookup method, over every trial and circle. The error of circle k splits into its bias
// (the mean over the trials: the same in every trial, e.g. the TOF wiggling at that range) and
// the noise about it; the bound models the noise only.
struct LookupStats {
  std::vector<Eigen::Vector3d> errors;                  // camera frame, mm
  std::vector<std::vector<Eigen::Vector3d>> by_circle;  // the same errors by board index
  std::vector<Eigen::Vector3d> rays;                    // unit camera ray by board index
  std::vector<Eigen::Vector3d> capture_means;           // mean error of one capture's circles
  double distance_mm = 0;
  int invalid = 0;
  Eigen::Vector3d bias() const {  // over all circles
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (const auto& e : errors) s += e;
    return errors.empty() ? s : Eigen::Vector3d(s / static_cast<double>(errors.size()));
  }
  std::optional<Eigen::Vector3d> circle_bias(std::size_t k) const {
    if (k >= by_circle.size() || by_circle[k].empty()) return std::nullopt;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (const auto& e : by_circle[k]) s += e;
    return Eigen::Vector3d(s / static_cast<double>(by_circle[k].size()));
  }
  // RMS over the circles of (circle bias − pose bias): the part of the bias that varies across
  // the board (a tilt or curvature of the looked-up plane). A circle mean over m trials carries
  // σ²/m of noise variance, subtracted so that few trials do not show noise as spread.
  Eigen::Vector3d bias_spread() const {
    const Eigen::Vector3d b = bias(), noise = sigma().cwiseAbs2();
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t k = 0; k < by_circle.size(); ++k)
      if (const auto cb = circle_bias(k)) {
        s += (*cb - b).cwiseAbs2() - noise / static_cast<double>(by_circle[k].size());
        ++n;
      }
    return n ? Eigen::Vector3d((s / n).cwiseMax(0.0).cwiseSqrt())
             : Eigen::Vector3d::Constant(std::nan(""));
  }
  // The noise of circle k in the TOF's own shape: σ_along² r̂r̂ᵀ + σ_across²(I − r̂r̂ᵀ), r̂ the
  // circle's camera ray, both pooled over the pose's circles about their own biases. The error
  // lies mostly along the ray (range), so x, y and z are strongly correlated in the camera
  // frame; the diagonal Σ of sigma() treats them as independent and its bound is 2-3x too high
  // (an estimator that uses the ray beats it).
  Eigen::Matrix3d ray_covariance(std::size_t k) const {
    double along = 0.0, across = 0.0;
    std::size_t n = 0, groups = 0;
    for (std::size_t c = 0; c < by_circle.size() && c < rays.size(); ++c) {
      const auto cb = circle_bias(c);
      if (!cb) continue;
      for (const auto& e : by_circle[c]) {
        const Eigen::Vector3d d = e - *cb;
        const double a = d.dot(rays[c]);
        along += a * a;
        across += d.squaredNorm() - a * a;
      }
      n += by_circle[c].size();
      ++groups;
    }
    const double dof = n > groups ? static_cast<double>(n - groups) : 1.0;
    const Eigen::Vector3d r = k < rays.size() ? rays[k] : Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d rr = r * r.transpose();
    return along / dof * rr + across / (2.0 * dof) * (Eigen::Matrix3d::Identity() - rr);
  }
  // Pooled σ about each circle's own bias (the noise the bound models).
  Eigen::Vector3d sigma() const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    std::size_t n = 0, groups = 0;
    for (std::size_t k = 0; k < by_circle.size(); ++k) {
      const auto cb = circle_bias(k);
      if (!cb) continue;
      for (const auto& e : by_circle[k]) s += (e - *cb).cwiseAbs2();
      n += by_circle[k].size();
      ++groups;
    }
    return n > groups ? Eigen::Vector3d((s / static_cast<double>(n - groups)).cwiseSqrt())
                      : Eigen::Vector3d::Constant(std::nan(""));
  }
  // Correlation of the z errors of two circles of the same capture, from the variance of the
  // capture means: var(mean) = σ²(1 + (n − 1)ρ)/n.
  double z_correlation(int circles) const {
    if (capture_means.size() < 2) return std::nan("");
    const double sz = sigma().z();
    double m = 0, v = 0;
    for (const auto& c : capture_means) m += c.z();
    m /= static_cast<double>(capture_means.size());
    for (const auto& c : capture_means) v += (c.z() - m) * (c.z() - m);
    v /= static_cast<double>(capture_means.size() - 1);
    return (v * circles / (sz * sz) - 1.0) / (circles - 1.0);
  }
};

// diagonal: the camera Σ as independent per-axis σ (sigma()), the bound of earlier versions, kept
// as a row to show what the ray's correlation is worth; otherwise ray_covariance().
HandEyeCrlb bound_for(const drivers::SimulationConfig& config,
                      const std::vector<CaptureMeasurement>& captures,
                      const std::vector<LookupStats>& stats, std::size_t capture_count,
                      const std::vector<int>& touched, bool diagonal = false) {
  HandEyeCrlbInput in;
  in.camera_to_end = config.camera.camera_to_end;
  in.touch_sigma_mm = config.robot.touch.sigma_mm;
  for (int k : touched) in.touch_base.push_back(config.scene.board->circle_center_base(k));
  for (std::size_t j = 0; j < captures.size() && j < capture_count; ++j) {
    in.end_to_base.push_back(captures[j].end_to_base);
    for (std::size_t t = 0; t < touched.size(); ++t)
      in.observations.push_back(
          {static_cast<int>(j), static_cast<int>(t),
           diagonal ? diagonal_covariance(stats[j].sigma()) : stats[j].ray_covariance(touched[t])});
  }
  return hand_eye_crlb(in);
}

// What the lookup's bias alone does to a calibration: every camera point is its true centre plus
// that circle's measured bias, the touches are exact, no noise. No estimator on these
// measurements can get below this error, and the bound (noise only) does not contain it.
std::optional<TransformError> bias_floor(const drivers::SimulationConfig& config,
                                         const std::vector<CaptureMeasurement>& captures,
                                         const std::vector<LookupStats>& stats, int lookup,
                                         const std::vector<int>& touched, SolverMethod method) {
  std::vector<CaptureMeasurement> biased = captures;
  for (std::size_t j = 0; j < biased.size() && j < stats.size(); ++j) {
    CaptureMeasurement& m = biased[j];
    m.found = true;
    for (std::size_t k = 0; k < m.truth.size(); ++k) {
      const auto b = stats[j].circle_bias(k);
      m.points[lookup][k] =
          b ? std::optional<Eigen::Vector3d>(m.truth[k] + *b) : std::optional<Eigen::Vector3d>();
    }
  }
  std::vector<TouchMeasurement> exact;
  for (int k : touched) {
    const Eigen::Vector3d c = config.scene.board->circle_center_base(k);
    exact.push_back({k, c, c});
  }
  SolverOptions o;
  o.method = method;
  o.check_conventions = false;
  const HandEyeResult r = solve(o, make_problem(config, biased, exact, lookup, biased.size()));
  if (!r.success) return std::nullopt;
  return transform_error(r.camera_to_end, config.camera.camera_to_end);
}

std::vector<std::string> row_of(const std::string& label, const Acc& a) {
  return {label,
          fmt(mean(a.ebar)),
          fmt(mean(a.rot_deg), 4),
          fmt(rms(a.rot_deg), 4),
          fmt(mean(a.trans_mm)),
          fmt(rms(a.trans_mm)),
          std::to_string(a.ebar.size()) +
              (a.failures ? " (" + std::to_string(a.failures) + " failed)" : "")};
}

const std::vector<std::string> kErrorHeader = {"method",
                                               "ē (mm)",
                                               "rot. err. mean (deg)",
                                               "rot. err. RMS (deg)",
                                               "trans. err. mean (mm)",
                                               "trans. err. RMS (mm)",
                                               "solves"};

}  // namespace

BenchReport run_bench(const BenchOptions& options, std::FILE* progress) {
  if (options.trials < 2) throw std::invalid_argument("--trials: need at least 2");
  const auto start = Clock::now();
  const drivers::SimulationConfig config = drivers::default_simulation();
  const drivers::BoardPlacement& board = *config.scene.board;
  const std::vector<int> touched = board.spec.corner_indices();
  const Eigen::Isometry3d truth = config.camera.camera_to_end;
  const PoseSet close = close_poses(config);
  const PoseSet far = far_poses(config, options.far_extra_mm);
  const int circles = board.spec.circle_count();

  // Pass 1: measure. Every method then sees the same captures and touches.
  std::vector<Trial> trials(static_cast<std::size_t>(options.trials));
  for (int t = 0; t < options.trials; ++t) {
    const std::uint64_t seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(t);
    Trial& tr = trials[t];
    CaptureOptions copt;
    copt.time_find_circles_grid = (t == 0);
    tr.close = measure_captures(config, close, seed, copt, &tr.close_range);
    tr.far = measure_captures(config, far, seed + 500000, {}, &tr.far_range);
    tr.clean = measure_touches(config, touched, seed);
    for (int n = 1; n <= 4; ++n) {
      std::map<int, Eigen::Vector3d> gross;
      for (int i = 0; i < n; ++i) gross[touched[i]] = kPaperGross[i];
      tr.fig7.push_back(measure_touches(config, touched, seed, gross));
    }
    tr.fig8 = measure_touches(config, touched, seed, {{touched[2], {10, 10, 10}}});
    if (progress) std::fprintf(progress, "bench: measured trial %d/%d\n", t + 1, options.trials);
  }

  // The lookup noise, per lookup method and pose (= distance), measured against the truth.
  std::map<std::string, std::array<std::vector<LookupStats>, kLookups.size()>> lookup_stats;
  for (const auto* set : {&close, &far}) {
    for (int l = 0; l < kLookupCount; ++l) {
      auto& stats = lookup_stats[set->name][l];
      stats.assign(set->poses.size(), {});
      for (const Trial& tr : trials) {
        const auto& caps = set->name == "close" ? tr.close : tr.far;
        for (std::size_t j = 0; j < caps.size(); ++j) {
          stats[j].distance_mm = caps[j].distance_mm;
          if (!caps[j].found) continue;
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          int n = 0;
          for (int k = 0; k < circles; ++k) {
            if (!caps[j].points[l][k]) {
              ++stats[j].invalid;
              continue;
            }
            const Eigen::Vector3d e = *caps[j].points[l][k] - caps[j].truth[k];
            stats[j].errors.push_back(e);
            stats[j].by_circle.resize(static_cast<std::size_t>(circles));
            stats[j].rays.resize(static_cast<std::size_t>(circles));
            stats[j].rays[static_cast<std::size_t>(k)] = caps[j].truth[k].normalized();
            stats[j].by_circle[static_cast<std::size_t>(k)].push_back(e);
            sum += e;
            ++n;
          }
          if (n == circles) stats[j].capture_means.push_back(sum / n);
        }
      }
    }
  }

  // The bounds: clean geometry, the simulator's noise, each lookup's measured Σ.
  std::map<std::string, HandEyeCrlb> bounds;  // "set|lookup|captures"
  for (int l = 0; l < kLookupCount; ++l) {
    const std::string lk(lookup_name(l));
    bounds["close|" + lk + "|8"] =
        bound_for(config, trials[0].close, lookup_stats["close"][l], 8, touched);
    bounds["close|" + lk + "|4"] =
        bound_for(config, trials[0].close, lookup_stats["close"][l], 4, touched);
    bounds["far|" + lk + "|8"] =
        bound_for(config, trials[0].far, lookup_stats["far"][l], 8, touched);
  }
  // The bound of earlier versions: the same, with a diagonal camera Σ (for the table only).
  std::map<std::string, HandEyeCrlb> diagonal_bounds;  // "set|lookup|captures"
  for (int l = 0; l < kLookupCount; ++l)
    diagonal_bounds["close|" + std::string(lookup_name(l)) + "|8"] =
        bound_for(config, trials[0].close, lookup_stats["close"][l], 8, touched, true);

  // Pass 2: solve.
  std::map<std::string, Acc> acc;
  SolverOptions base_options;
  base_options.check_conventions = false;  // the bench knows its convention; 20x faster
  auto run_as = [&](const std::string& condition, int l, const std::string& name,
                    const SolverOptions& o, const HandEyeProblem& p) {
    const auto t0 = Clock::now();
    const HandEyeResult r = solve(o, p);
    const double s = seconds_since(t0);
    score(acc[key(condition, l, name)], r, truth, s);
    return r;
  };
  auto run = [&](const std::string& condition, int l, SolverMethod method,
                 const HandEyeProblem& p) {
    SolverOptions o = base_options;
    o.method = method;
    return run_as(condition, l, std::string(to_string(method)), o, p);
  };
  // robust without its joint refinement (the screened Danish IRLS alone): what the stated noise
  // buys, on the lookups that state it.
  SolverOptions irls_only = base_options;
  irls_only.joint_refinement = false;

  // The peach runs: calibration and frame (raw, or range-corrected with the camera's range
  // calibration fitted on the trial's close and far board captures together).
  enum PeachRun { kOursRange, kOursPlane, kPaper, kTruthRaw, kTruthCorrected, kPeachRuns };
  std::vector<std::vector<double>> peach_errors(kPeachRuns);
  std::vector<std::map<int, std::vector<double>>> peach_err(kPeachRuns);
  std::map<int, std::vector<Eigen::Vector3d>> peach_calc_ours;
  std::vector<RangeCalibrationFit> peach_range_fits;
  std::vector<double> localization_seconds;
  int peach_unmatched = 0;
  std::string peach_status;
  const ColorPeachDetector detector;

  for (int t = 0; t < options.trials; ++t) {
    const Trial& tr = trials[t];
    Eigen::Isometry3d ours = Eigen::Isometry3d::Identity(), ours_range = ours, paper = ours;
    bool have_ours = false, have_ours_range = false, have_paper = false;
    for (int l = 0; l < kLookupCount; ++l) {
      const HandEyeProblem clean = make_problem(config, tr.close, tr.clean, l, 8);
      run_as("clean", l, kRobustIrls, irls_only, clean);
      for (SolverMethod m : kAllSolverMethods) {
        const HandEyeResult r = run("clean", l, m, clean);
        if (r.success && m == SolverMethod::robust && l == kPlane)
          ours = r.camera_to_end, have_ours = true;
        if (r.success && m == SolverMethod::robust && l == kPlaneRange)
          ours_range = r.camera_to_end, have_ours_range = true;
        if (r.success && m == SolverMethod::svd && l == kInterpolate)
          paper = r.camera_to_end, have_paper = true;
      }
      // The ML estimator that knows the measured noise model: what the bound is worth.
      {
        HandEyeMlInput in;
        in.touch_sigma_mm = config.robot.touch.sigma_mm;
        for (const TouchMeasurement& tm : tr.clean) in.touch_measured.push_back(tm.recorded_mm);
        for (std::size_t j = 0; j < tr.close.size(); ++j) {
          in.end_to_base.push_back(tr.close[j].end_to_base);
          if (!tr.close[j].found) continue;
          for (std::size_t k = 0; k < touched.size(); ++k)
            if (const auto& q = tr.close[j].points[l][touched[k]])
              in.observations.push_back({static_cast<int>(j), static_cast<int>(k), *q,
                                         lookup_stats["close"][l][j].ray_covariance(touched[k])});
        }
        const auto t0 = Clock::now();
        const HandEyeMlEstimate ml = hand_eye_ml_estimate(in);
        const double s = seconds_since(t0);
        Acc& a = acc[key("clean", l, "ml-noise-model")];
        if (ml.ok)
          score_transform(a, ml.camera_to_end, truth, ebar_of(clean, config, ml.camera_to_end), s);
        else
          ++a.failures;
      }
      for (const Classic& c : kClassics) {
        Eigen::Isometry3d x;
        const auto t0 = Clock::now();
        const bool ok = classic_hand_eye(config, tr.close, c.method, x);
        const double s = seconds_since(t0);
        Acc& a = acc[key("clean", l, c.name)];
        if (ok)
          score_transform(a, x, truth, ebar_of(clean, config, x), s);
        else
          ++a.failures;
      }
      const HandEyeProblem far_problem = make_problem(config, tr.far, tr.clean, l, 8);
      for (SolverMethod m : {SolverMethod::svd, SolverMethod::danish_svd, SolverMethod::robust})
        run("far", l, m, far_problem);
      for (int n = 1; n <= 4; ++n) {
        const HandEyeProblem p = make_problem(config, tr.close, tr.fig7[n - 1], l, 8);
        for (SolverMethod m : kFig7) run("gross" + std::to_string(n), l, m, p);
        if (n == 4) run_as("gross4", l, kRobustIrls, irls_only, p);
      }
      const HandEyeProblem four = make_problem(config, tr.close, tr.clean, l, 4);
      const HandEyeProblem four_gross = make_problem(config, tr.close, tr.fig8, l, 4);
      for (SolverMethod m : {SolverMethod::svd, SolverMethod::danish_svd, SolverMethod::robust}) {
        run("fig8-clean", l, m, four);
        const HandEyeResult r = run("fig8-gross", l, m, four_gross);
        Acc& a = acc[key("fig8-gross", l, std::string(to_string(m)))];
        const auto& s = r.suspect_touch_points;
        if (s.size() == 1 && s[0] == touched[2])
          ++a.suspect_hits;
        else if (!s.empty())
          ++a.suspect_false;
      }
    }

    // The same close frames (same seed) with the range calibration of the next trial's captures:
    // independent noise, so what plane+range gains is not its own frames' noise fitted away.
    if (const Trial& other = trials[(t + 1) % options.trials]; other.close_range.fit) {
      CaptureOptions copt;
      copt.range_calibration = &other.close_range.fit->calibration;
      const std::uint64_t seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(t);
      const std::vector<CaptureMeasurement> cross = measure_captures(config, close, seed, copt);
      run("clean-cross-fit", kPlaneRange, SolverMethod::robust,
          make_problem(config, cross, tr.clean, kPlaneRange, 8));
    }

    // Table 5: the peaches from the picking pose, with our calibration and the paper's.
    if (t < options.peach_trials && have_ours && have_ours_range && have_paper) {
      const Frame frame = render_picking_frame(config, options.seed * 7919ULL + t);
      Frame corrected = frame;
      corrected.depth = frame.depth.clone();
      {
        // Close and far board captures: 0.5-1.25 m, the camera's working range here.
        std::vector<RangeSample> samples = tr.close_range.samples;
        for (RangeSample s : tr.far_range.samples) {
          s.capture += static_cast<int>(tr.close.size());
          samples.push_back(s);
        }
        try {
          peach_range_fits.push_back(fit_range_model(samples, range_options(config)));
          peach_range_fits.back().calibration.apply(corrected);
        } catch (const std::invalid_argument& e) {
          peach_status = std::string("range calibration: ") + e.what();
        }
      }
      const Eigen::Isometry3d end_to_base =
          pose_to_transform(config.picking_pose, config.robot.format);
      const std::pair<Eigen::Isometry3d, const Frame*> runs[kPeachRuns] = {{ours_range, &corrected},
                                                                           {ours, &frame},
                                                                           {paper, &frame},
                                                                           {truth, &frame},
                                                                           {truth, &corrected}};
      for (int c = 0; c < kPeachRuns; ++c) {
        const auto t0 = Clock::now();
        const PeachLocalization loc =
            localize_peaches(*runs[c].second, detector, runs[c].first, end_to_base);
        if (c == 0) localization_seconds.push_back(seconds_since(t0));
        if (!loc.success) {
          peach_status = loc.diagnostics.empty() ? "failed" : loc.diagnostics[0].message;
          continue;
        }
        for (const LocalizedPeach& lp : loc.peaches) {
          if (!lp.center_base) continue;
          int best = -1;
          double best_d = 60.0;  // a detection farther than this from every peach is no match
          for (std::size_t i = 0; i < config.scene.peaches.size(); ++i) {
            const double d = (*lp.center_base - config.scene.peaches[i].center_base).norm();
            if (d < best_d) best_d = d, best = static_cast<int>(i);
          }
          if (best < 0) {
            if (c == 0) ++peach_unmatched;
            continue;
          }
          peach_errors[c].push_back(best_d);
          peach_err[c][best].push_back(best_d);
          if (c == 0) peach_calc_ours[best].push_back(*lp.center_base);
        }
      }
    }
    if (progress) std::fprintf(progress, "bench: solved trial %d/%d\n", t + 1, options.trials);
  }

  // ---- Tables ----
  BenchReport rep;
  auto get = [&](const std::string& cond, int l, const std::string& m) -> const Acc& {
    return acc[key(cond, l, m)];
  };
  auto bound = [&](const std::string& k) -> const HandEyeCrlb& { return bounds[k]; };

  // Lookup noise (the Σ the bounds use).
  {
    Table tab{"lookup_noise",
              "Lookup error of the camera points against the truth (per pose, all 20 circles)",
              {"set", "pose", "distance (mm)", "lookup", "bias x", "bias y", "bias z",
               "bias z spread over circles", "σx", "σy", "σz", "z corr. within capture", "invalid"},
              {},
              "Camera frame, mm. Bias: the mean error over all trials and circles of the pose; "
              "its spread: the RMS over the circles of each circle's own mean error about it. "
              "σ: the noise about each circle's own mean (pooled), which is what the bounds use, "
              "each circle independent. The bias is not noise: it is the same in every trial, "
              "so no estimator averages it away (see the bias floor below)."};
    for (const auto& [set, per_lookup] : lookup_stats)
      for (int l = 0; l < kLookupCount; ++l)
        for (std::size_t j = 0; j < per_lookup[l].size(); ++j) {
          const LookupStats& s = per_lookup[l][j];
          const Eigen::Vector3d b = s.bias(), sg = s.sigma();
          tab.rows.push_back({set, std::to_string(j + 1), fmt(s.distance_mm, 0), lookup_name(l),
                              fmt(b.x()), fmt(b.y()), fmt(b.z()), fmt(s.bias_spread().z()),
                              fmt(sg.x()), fmt(sg.y()), fmt(sg.z()),
                              fmt(s.z_correlation(circles), 2), std::to_string(s.invalid)});
        }
    rep.tables.push_back(tab);
  }

  // The bound itself.
  {
    Table tab{"crlb",
              "Cramér-Rao lower bound of camera->end (RMS over the three axes)",
              {"geometry", "lookup", "rotation (deg)", "translation (mm)", "σ_rot x,y,z (deg)",
               "σ_trans x,y,z (mm)"},
              {},
              "σ_touch = " + fmt(config.robot.touch.sigma_mm, 2) +
                  " mm (the simulated robot's TouchError), camera Σ from the lookup noise table, "
                  "the four corner circles touched; touch centres are nuisance parameters "
                  "(Schur complement)."};
    auto row = [&](const std::string& k, const HandEyeCrlb& b, const std::string& suffix) {
      const auto a = k.find('|'), c = k.rfind('|');
      tab.rows.push_back(
          {k.substr(0, a) + ", " + k.substr(c + 1) + " captures" + suffix,
           k.substr(a + 1, c - a - 1), fmt(b.rotation_rms_deg, 4), fmt(b.translation_rms_mm, 3),
           fmt(b.rotation_sigma_deg.x(), 4) + ", " + fmt(b.rotation_sigma_deg.y(), 4) + ", " +
               fmt(b.rotation_sigma_deg.z(), 4),
           fmt(b.translation_sigma_mm.x()) + ", " + fmt(b.translation_sigma_mm.y()) + ", " +
               fmt(b.translation_sigma_mm.z())});
    };
    for (const auto& [k, b] : bounds) row(k, b, "");
    for (const auto& [k, b] : diagonal_bounds)
      if (b.valid) row(k, b, ", diagonal camera Σ (earlier versions)");
    rep.tables.push_back(tab);
  }

  // The bias floor: the error the lookup's measured bias alone causes, beside the bound.
  std::map<std::string, TransformError> floors;  // "lookup|method"
  {
    Table tab{"bias_floor",
              "The lookup bias alone: the error floor the bound does not contain",
              {"lookup", "method", "bias-only trans. err. (mm)", "bias-only rot. err. (deg)",
               "CRLB trans. (mm)", "CRLB rot. (deg)", "sqrt(CRLB² + bias²) trans. (mm)",
               "measured trans. err. RMS (mm)", "measured rot. err. RMS (deg)"},
              {},
              "Close poses, 8 captures, the four corner circles: every camera point is its true "
              "centre plus that circle's measured bias (lookup noise table), the touches exact, no "
              "noise, solved like the trials. The bias is the same in every trial, so it adds to "
              "the noise-limited error instead of averaging out; the CRLB ratios in the targets "
              "are against the noise-only bound and keep it in. Each circle's bias is a mean over "
              "the trials, so it still carries σ/sqrt(trials) of noise: with few trials (--quick) "
              "the floor of a noisy lookup (interpolate) is overstated."};
    for (std::size_t l = 0; l < kLookups.size(); ++l) {
      const std::string lk(lookup_name(l));
      const HandEyeCrlb& b = bound("close|" + lk + "|8");
      for (SolverMethod m : {SolverMethod::svd, SolverMethod::robust}) {
        const std::string ms(to_string(m));
        const std::optional<TransformError> f = bias_floor(
            config, trials[0].close, lookup_stats["close"][l], static_cast<int>(l), touched, m);
        if (f) floors[lk + "|" + ms] = *f;
        const Acc& a = get("clean", l, ms);
        tab.rows.push_back({lk, ms, f ? fmt(f->translation_mm) : "failed",
                            f ? fmt(f->rotation_deg, 4) : "failed", fmt(b.translation_rms_mm),
                            fmt(b.rotation_rms_deg, 4),
                            f ? fmt(std::hypot(b.translation_rms_mm, f->translation_mm)) : "n/a",
                            fmt(rms(a.trans_mm)), fmt(rms(a.rot_deg), 4)});
      }
    }
    rep.tables.push_back(tab);
  }

  auto crlb_rows = [&](Table& tab, const std::string& cond, const std::string& bkey,
                       const std::vector<std::string>& methods) {
    for (int l = 0; l < kLookupCount; ++l) {
      const HandEyeCrlb& b = bound(bkey.substr(0, bkey.find('|')) + "|" + lookup_name(l) +
                                   bkey.substr(bkey.find('|')));
      for (const std::string& m : methods) {
        const Acc& a = get(cond, l, m);
        std::vector<std::string> row = row_of(m, a);
        row.insert(row.begin() + 1, lookup_name(l));
        row.push_back(fmt(rms(a.rot_deg) / b.rotation_rms_deg, 2));
        row.push_back(fmt(rms(a.trans_mm) / b.translation_rms_mm, 2));
        tab.rows.push_back(row);
      }
    }
  };
  std::vector<std::string> header = kErrorHeader;
  header.insert(header.begin() + 1, "lookup");
  header.push_back("rot. RMS / CRLB");
  header.push_back("trans. RMS / CRLB");

  {
    Table tab{"table1",
              "Table 1: without gross errors",
              header,
              {},
              "Paper (real rig): ē = 4.18 (SVD), 4.00 (LM), 4.00 (Danish-DQ), 3.89 (Danish-SVD) "
              "mm. Eight taught poses, the four corner circles touched."};
    std::vector<std::string> ms;
    for (SolverMethod m : kTable1) ms.emplace_back(to_string(m));
    ms.push_back(kRobustIrls);
    ms.push_back("ml-noise-model");
    crlb_rows(tab, "clean", "close|8", ms);
    rep.tables.push_back(tab);
  }
  {
    std::vector<std::string> h = {
        "weight function",     "lookup", "ē (mm)", "iterations (mean)", "rot. err. RMS (deg)",
        "trans. err. RMS (mm)"};
    Table tab{"table2",
              "Table 2: weight functions, without gross errors",
              h,
              {},
              "Paper: ē 3.893 / 3.972 / 3.927 / 3.918 mm, iterations 7 / 10 / 8 / 9 (Danish, "
              "Huber, IGG I, IGG III)."};
    for (int l = 0; l < kLookupCount; ++l)
      for (SolverMethod m : kTable2) {
        const Acc& a = get("clean", l, std::string(to_string(m)));
        tab.rows.push_back({std::string(to_string(m)), lookup_name(l), fmt(mean(a.ebar)),
                            fmt(mean(a.iterations), 1), fmt(rms(a.rot_deg), 4),
                            fmt(rms(a.trans_mm))});
      }
    rep.tables.push_back(tab);
  }
  {
    Table tab{"table3",
              "Table 3: per-axis absolute error of the points, danish-svd (end frame)",
              {"lookup", "statistic", "E_x (mm)", "E_y (mm)", "E_z (mm)"},
              {},
              "Paper: max 4.02 / 4.73 / 7.45, min 0.016 / 0.012 / 0.032, mean 1.37 / 1.43 / 2.67 "
              "mm. Means over the trials of each trial's max, min and mean."};
    for (int l = 0; l < kLookupCount; ++l) {
      const Acc& a = get("clean", l, "danish-svd");
      const std::string lk(lookup_name(l));
      tab.rows.push_back(
          {lk, "maximum", fmt(mean(a.ex_max)), fmt(mean(a.ey_max)), fmt(mean(a.ez_max))});
      tab.rows.push_back(
          {lk, "minimum", fmt(mean(a.ex_min), 4), fmt(mean(a.ey_min), 4), fmt(mean(a.ez_min), 4)});
      tab.rows.push_back(
          {lk, "average", fmt(mean(a.ex_mean)), fmt(mean(a.ey_mean)), fmt(mean(a.ez_mean))});
    }
    rep.tables.push_back(tab);
  }
  {
    Table tab{"table4",
              "Table 4: far versus close camera poses",
              {"lookup", "method", "poses", "max E_z (mm)", "min E_z (mm)", "mean E_z (mm)",
               "ē (mm)", "trans. err. RMS (mm)", "rot. err. RMS (deg)", "trans. RMS / CRLB"},
              {},
              "close: the eight taught poses (" + fmt(trials[0].close.front().distance_mm, 0) +
                  "-" + fmt(trials[0].close.back().distance_mm, 0) +
                  " mm from the board); far: the same views " + fmt(options.far_extra_mm, 0) +
                  " mm farther back along the optical axis (rendered without the arm's reach "
                  "check). Paper: ē 6.53 (far) vs 3.95 (close) mm, mean E_z 4.84 vs 2.87 mm."};
    for (int l = 0; l < kLookupCount; ++l)
      for (const std::string m : {"svd", "danish-svd", "robust"})
        for (const std::string set : {"far", "close"}) {
          const Acc& a = get(set == "far" ? "far" : "clean", l, m);
          const std::string lk(lookup_name(l));
          tab.rows.push_back(
              {lk, m, set, fmt(mean(a.ez_max)), fmt(mean(a.ez_min), 4), fmt(mean(a.ez_mean)),
               fmt(mean(a.ebar)), fmt(rms(a.trans_mm)), fmt(rms(a.rot_deg), 4),
               fmt(rms(a.trans_mm) / bound(set + "|" + lk + "|8").translation_rms_mm, 2)});
        }
    rep.tables.push_back(tab);
  }
  {
    std::vector<std::string> h = {"corrupted touch points",
                                  "lookup",
                                  "method",
                                  "ē (mm)",
                                  "rot. err. mean (deg)",
                                  "rot. err. RMS (deg)",
                                  "trans. err. mean (mm)",
                                  "trans. err. RMS (mm)",
                                  "trans. RMS / clean CRLB"};
    Table tab{"fig7",
              "Fig. 7: the paper's gross errors on 0..4 touch points",
              h,
              {},
              "Gross errors (1,0,1), (-1,0,1), (0,-1,0), (1,-1,0) mm added to the first n touch "
              "points in touch order (upper left, upper right, lower left, lower right)."};
    auto row = [&](int l, const std::string& m, int n) {
      const Acc& a = get(n == 0 ? "clean" : "gross" + std::to_string(n), l, m);
      const std::string lk(lookup_name(l));
      tab.rows.push_back(
          {std::to_string(n), lk, m, fmt(mean(a.ebar)), fmt(mean(a.rot_deg), 4),
           fmt(rms(a.rot_deg), 4), fmt(mean(a.trans_mm)), fmt(rms(a.trans_mm)),
           fmt(rms(a.trans_mm) / bound("close|" + lk + "|8").translation_rms_mm, 2)});
    };
    for (int l = 0; l < kLookupCount; ++l) {
      for (SolverMethod m : kFig7)
        for (int n = 0; n <= 4; ++n) row(l, std::string(to_string(m)), n);
      for (int n : {0, 4}) row(l, kRobustIrls, n);
    }
    rep.tables.push_back(tab);
  }
  {
    std::vector<std::string> h = {"lookup", "method", "data"};
    for (int k : touched) h.push_back("touch " + std::to_string(k) + " mean |e| (mm)");
    h.insert(h.end(), {"trans. err. RMS (mm)", "suspect named", "other suspects"});
    Table tab{"fig8",
              "Fig. 8: (10,10,10) mm on touch point 3, the first four captures",
              h,
              {},
              "Touch point 3 in touch order is board circle " + std::to_string(touched[2]) +
                  ". 'suspect named': trials whose result names exactly that touch point."};
    for (int l = 0; l < kLookupCount; ++l)
      for (const std::string m : {"svd", "danish-svd", "robust"})
        for (const std::string cond : {"fig8-clean", "fig8-gross"}) {
          const Acc& a = get(cond, l, m);
          std::vector<std::string> row = {lookup_name(l), m,
                                          cond == "fig8-clean" ? "normal" : "interference"};
          for (int k : touched) {
            const auto it = a.per_touch.find(k);
            row.push_back(it == a.per_touch.end() ? "n/a" : fmt(mean(it->second)));
          }
          row.push_back(fmt(rms(a.trans_mm)));
          row.push_back(cond == "fig8-gross"
                            ? std::to_string(a.suspect_hits) + "/" + std::to_string(a.ebar.size())
                            : "");
          row.push_back(cond == "fig8-gross" ? std::to_string(a.suspect_false) : "");
          tab.rows.push_back(row);
        }
    rep.tables.push_back(tab);
  }
  {
    Table tab{"classics",
              "The classical AX = XB methods on the same captures",
              header,
              {},
              "OpenCV cv::calibrateHandEye, gripper2base = end_to_base (mm), target2cam from "
              "cv::solvePnP of the detected centres on the board model with the camera "
              "intrinsics. They use the images only (no depth, no touch points), so the lookup "
              "column only changes their ē; rotation/translation errors are the same in both "
              "rows."};
    std::vector<std::string> ms;
    for (const Classic& c : kClassics) ms.emplace_back(c.name);
    crlb_rows(tab, "clean", "close|8", ms);
    rep.tables.push_back(tab);
  }
  {
    Table tab{"lookup_comparison",
              "Lookup: interpolate (the paper) versus plane",
              header,
              {},
              "Every method without gross errors, the same frames."};
    std::vector<std::string> ms;
    for (SolverMethod m : kAllSolverMethods) ms.emplace_back(to_string(m));
    crlb_rows(tab, "clean", "close|8", ms);
    rep.tables.push_back(tab);
  }

  // Table 5.
  const int peach_trials = std::min(options.peach_trials, options.trials);
  {
    Table tab{"table5", "Table 5: peach positioning", {}, {}, ""};
    tab.header = {"peach",
                  "true centre (mm)",
                  "calculated, ours (mm)",
                  "E ours (mm)",
                  "E ours, no range calibration (mm)",
                  "E paper pipeline (mm)",
                  "E true calibration, range-corrected (mm)",
                  "E true calibration, raw (mm)",
                  "found"};
    for (std::size_t i = 0; i < config.scene.peaches.size(); ++i) {
      const Eigen::Vector3d& c = config.scene.peaches[i].center_base;
      const int id = static_cast<int>(i);
      Eigen::Vector3d calc = Eigen::Vector3d::Constant(std::nan(""));
      if (!peach_calc_ours[id].empty()) {
        calc.setZero();
        for (const auto& p : peach_calc_ours[id]) calc += p;
        calc /= static_cast<double>(peach_calc_ours[id].size());
      }
      auto v3 = [](const Eigen::Vector3d& v) {
        return "(" + fmt(v.x(), 1) + ", " + fmt(v.y(), 1) + ", " + fmt(v.z(), 1) + ")";
      };
      tab.rows.push_back(
          {std::to_string(i + 1), v3(c), v3(calc), fmt(mean(peach_err[kOursRange][id]), 2),
           fmt(mean(peach_err[kOursPlane][id]), 2), fmt(mean(peach_err[kPaper][id]), 2),
           fmt(mean(peach_err[kTruthCorrected][id]), 2), fmt(mean(peach_err[kTruthRaw][id]), 2),
           std::to_string(peach_err[kOursRange][id].size()) + "/" + std::to_string(peach_trials)});
    }
    tab.note =
        "Sphere-fit centres (peach_localization) from the picking pose, base frame, " +
        std::to_string(peach_trials) +
        " trials; ours = robust + plane+range with the picking frame range-corrected (the range "
        "calibration fitted on the trial's 16 close and far board captures: the camera's, once), "
        "no range calibration = robust + plane on the raw frame (the previous pipeline), paper "
        "pipeline = svd + interpolate on the raw frame, true calibration = the simulator's "
        "camera_to_end (the localization's own error). Median E: ours " +
        fmt(median(peach_errors[kOursRange]), 2) + " mm, without range calibration " +
        fmt(median(peach_errors[kOursPlane]), 2) + " mm, paper " +
        fmt(median(peach_errors[kPaper]), 2) + " mm, true calibration " +
        fmt(median(peach_errors[kTruthCorrected]), 2) + " mm range-corrected and " +
        fmt(median(peach_errors[kTruthRaw]), 2) +
        " mm raw; unmatched detections: " + std::to_string(peach_unmatched) +
        (peach_status.empty() ? "" : "; a localization failed: " + peach_status) +
        ". Paper: errors basically within 5 mm.";
    rep.tables.push_back(tab);
  }

  // The range calibrations themselves.
  {
    Table tab{"range_calibration",
              "TOF range calibration (range_calibration.hpp), mean over the trials",
              {"fitted on", "fits", "samples", "light", "dark", "outliers",
               "residual RMS before (mm)", "after (mm)", "binned systematic RMS before (mm)",
               "after (mm)", "range span (mm)", "fit time (ms)"},
              {},
              ""};
    auto add = [&](const std::string& what, const std::vector<const RangeCalibrationFit*>& fits,
                   const std::vector<double>& seconds) {
      std::vector<double> n, light, dark, out, rb, ra, bb, ba, lo, hi;
      for (const RangeCalibrationFit* f : fits) {
        n.push_back(f->samples), light.push_back(f->light_samples);
        dark.push_back(f->dark_samples), out.push_back(f->outliers);
        rb.push_back(f->rms_before_mm), ra.push_back(f->rms_after_mm);
        bb.push_back(f->binned_rms_before_mm), ba.push_back(f->binned_rms_after_mm);
        lo.push_back(f->calibration.range_min_mm()), hi.push_back(f->calibration.range_max_mm());
      }
      tab.rows.push_back({what, std::to_string(fits.size()), fmt(mean(n), 0), fmt(mean(light), 0),
                          fmt(mean(dark), 0), fmt(mean(out), 1), fmt(mean(rb), 2), fmt(mean(ra), 2),
                          fmt(mean(bb), 2), fmt(mean(ba), 2),
                          fmt(mean(lo), 0) + "-" + fmt(mean(hi), 0),
                          seconds.empty() ? "" : fmt(1e3 * mean(seconds), 1)});
    };
    std::vector<const RangeCalibrationFit*> close_fits, far_fits, peach_fits;
    std::vector<double> close_s, far_s;
    int failed = 0;
    for (const Trial& tr : trials) {
      if (tr.close_range.fit) close_fits.push_back(&*tr.close_range.fit);
      if (tr.far_range.fit) far_fits.push_back(&*tr.far_range.fit);
      failed += !tr.close_range.fit + !tr.far_range.fit;
      close_s.push_back(tr.close_range.seconds), far_s.push_back(tr.far_range.seconds);
    }
    for (const RangeCalibrationFit& f : peach_range_fits) peach_fits.push_back(&f);
    add("close poses (8 captures)", close_fits, close_s);
    add("far poses (8 captures)", far_fits, far_s);
    add("close + far (16, for the peaches)", peach_fits, {});
    tab.note =
        "Each trial fits its own: the residual (measured − true range along the pixel ray, the "
        "board pose from cv::solvePnP of the circles) on light and dark print, modelled as a "
        "cubic B-spline in the range plus a piecewise-linear term in the range-normalised "
        "amplitude. The residual RMS holds the random range noise; the binned RMS (mean per 25 "
        "mm x amplitude cell) is the systematic part. Failed fits: " +
        std::to_string(failed) + ". Trial 1's close fit:\n\n```\n" +
        (trials[0].close_range.fit ? trials[0].close_range.fit->report()
                                   : trials[0].close_range.error + "\n") +
        "```";
    rep.tables.push_back(tab);
  }

  // Speed.
  {
    Table tab{"speed",
              "Speed (this machine, mean per call)",
              {"what", "ms"},
              {},
              "Measured inside the bench with steady_clock (not a benchmark harness: see bench/ "
              "for the Google Benchmark figures, including the daemon's HTTP solve). Solves run "
              "with check_conventions = false."};
    for (SolverMethod m : kAllSolverMethods)
      tab.rows.push_back(
          {"solve " + std::string(to_string(m)) + " (8 captures, plane)",
           fmt(1e3 * mean(get("clean", kPlane, std::string(to_string(m))).seconds), 3)});
    tab.rows.push_back({"ml-noise-model (8 captures, plane)",
                        fmt(1e3 * mean(get("clean", kPlane, "ml-noise-model").seconds), 3)});
    tab.rows.push_back({"cv::calibrateHandEye tsai incl. solvePnP",
                        fmt(1e3 * mean(get("clean", kPlane, "opencv-tsai").seconds), 3)});
    std::vector<double> det, fcg;
    int fcg_found = 0;
    for (const CaptureMeasurement& m : trials[0].close) {
      det.push_back(m.detect_seconds);
      fcg.push_back(m.find_circles_grid_seconds);
      fcg_found += m.find_circles_grid_found;
    }
    tab.rows.push_back({"detect_board (section 3.2)", fmt(1e3 * mean(det), 2)});
    {
      std::vector<double> fit_s;
      for (const Trial& tr : trials) fit_s.push_back(tr.close_range.seconds);
      tab.rows.push_back(
          {"range calibration: sampling + fit (8 captures)", fmt(1e3 * mean(fit_s), 1)});
    }
    tab.rows.push_back({"cv::findCirclesGrid (found " + std::to_string(fcg_found) + "/" +
                            std::to_string(fcg.size()) + ")",
                        fmt(1e3 * mean(fcg), 2)});
    tab.rows.push_back(
        {"localize_peaches (picking frame)", fmt(1e3 * mean(localization_seconds), 1)});
    tab.rows.push_back({"HTTP solve", "see bench/"});
    rep.tables.push_back(tab);
  }

  // ---- Summary and targets ----
  // The default method's lookup: plane+range when it beats plane (translation RMS, clean).
  const int ol = rms(get("clean", kPlaneRange, "robust").trans_mm) <
                         rms(get("clean", kPlane, "robust").trans_mm)
                     ? kPlaneRange
                     : kPlane;
  const std::string ol_name = lookup_name(ol);
  const HandEyeCrlb& clean_bound = bound("close|" + ol_name + "|8");
  const HandEyeCrlb& plane_bound = bound("close|plane|8");
  const Acc& robust_ours = get("clean", ol, "robust");
  const Acc& robust_plane = get("clean", kPlane, "robust");
  const Acc& robust_gross = get("gross4", ol, "robust");
  const Acc& svd_gross = get("gross4", ol, "svd");
  const Acc& paper_pipe = get("clean", kInterpolate, "svd");
  rep.summary["crlb_ratio_translation"] =
      rms(robust_ours.trans_mm) / clean_bound.translation_rms_mm;
  rep.summary["crlb_ratio_rotation"] = rms(robust_ours.rot_deg) / clean_bound.rotation_rms_deg;
  rep.summary["crlb_ratio_translation_plane"] =
      rms(robust_plane.trans_mm) / plane_bound.translation_rms_mm;
  rep.summary["crlb_ratio_rotation_plane"] =
      rms(robust_plane.rot_deg) / plane_bound.rotation_rms_deg;
  rep.summary["gross_crlb_ratio_translation"] =
      rms(robust_gross.trans_mm) / clean_bound.translation_rms_mm;
  rep.summary["gross_crlb_ratio_rotation"] =
      rms(robust_gross.rot_deg) / clean_bound.rotation_rms_deg;
  rep.summary["gross_svd_crlb_ratio_translation"] =
      rms(svd_gross.trans_mm) / clean_bound.translation_rms_mm;
  rep.summary["ebar_paper_pipeline_mm"] = mean(paper_pipe.ebar);
  rep.summary["ebar_ours_mm"] = mean(robust_ours.ebar);
  rep.summary["ebar_ours_plane_mm"] = mean(robust_plane.ebar);
  rep.summary["translation_error_rms_mm"] = rms(robust_ours.trans_mm);
  rep.summary["translation_error_rms_plane_mm"] = rms(robust_plane.trans_mm);
  rep.summary["peach_median_error_mm"] = median(peach_errors[kOursRange]);
  rep.summary["peach_median_error_uncorrected_mm"] = median(peach_errors[kOursPlane]);
  rep.summary["crlb_translation_mm"] = clean_bound.translation_rms_mm;
  rep.summary["crlb_rotation_deg"] = clean_bound.rotation_rms_deg;
  const HandEyeCrlb& diagonal = diagonal_bounds["close|" + ol_name + "|8"];
  rep.summary["crlb_diagonal_translation_mm"] = diagonal.translation_rms_mm;
  rep.summary["crlb_diagonal_rotation_deg"] = diagonal.rotation_rms_deg;
  auto floor_of = [&](const std::string& lookup, bool rotation) {
    const auto it = floors.find(lookup + "|robust");
    if (it == floors.end()) return std::nan("");
    return rotation ? it->second.rotation_deg : it->second.translation_mm;
  };
  rep.summary["bias_floor_translation_mm"] = floor_of(ol_name, false);
  rep.summary["bias_floor_rotation_deg"] = floor_of(ol_name, true);
  rep.summary["bias_floor_translation_plane_mm"] = floor_of("plane", false);
  rep.summary["trials"] = options.trials;

  auto verdict = [](bool ok) { return ok ? std::string("MET") : std::string("MISSED"); };
  const double rt = rep.summary["crlb_ratio_translation"], rr = rep.summary["crlb_ratio_rotation"];
  const double gt = rep.summary["gross_crlb_ratio_translation"],
               gr = rep.summary["gross_crlb_ratio_rotation"];
  const double eb = rep.summary["ebar_paper_pipeline_mm"] / rep.summary["ebar_ours_mm"];
  rep.notes.push_back(
      "The default method's lookup below is " + ol_name +
      " (plane on the frames after the TOF range calibration fitted on the same 8 captures); "
      "robust + plane without it: translation " +
      fmt(rep.summary["crlb_ratio_translation_plane"], 2) + "x, rotation " +
      fmt(rep.summary["crlb_ratio_rotation_plane"], 2) + "x of its bound, RMS " +
      fmt(rms(robust_plane.trans_mm)) + " mm vs " + fmt(rms(robust_ours.trans_mm)) + " mm, ē " +
      fmt(rep.summary["ebar_ours_plane_mm"]) + " mm.");
  {
    const Acc& cross = get("clean-cross-fit", kPlaneRange, "robust");
    const Acc& own = get("clean", kPlaneRange, "robust");
    rep.notes.push_back(
        "Fitting the range calibration on the very captures it corrects could fit their noise "
        "away; with the calibration of another trial's captures (independent noise) robust + "
        "plane+range has a camera->end error of " +
        fmt(rms(cross.trans_mm)) + " mm / " + fmt(rms(cross.rot_deg), 4) + " deg RMS, against " +
        fmt(rms(own.trans_mm)) + " mm / " + fmt(rms(own.rot_deg), 4) + " deg with its own (" +
        std::to_string(cross.trans_mm.size()) + " trials).");
    rep.summary["translation_error_rms_cross_fit_mm"] = rms(cross.trans_mm);
  }
  rep.notes.push_back(verdict(rt <= 1.2 && rr <= 1.2) + ": robust + " + ol_name +
                      " without gross errors within 1.2x of the CRLB: translation " + fmt(rt, 2) +
                      "x, rotation " + fmt(rr, 2) + "x.");
  rep.notes.push_back(
      "The bound takes each camera point's noise in the TOF's shape (along its ray, and across "
      "it, measured per pose). With a diagonal Σ instead (independent x, y, z; earlier versions) "
      "it would be " +
      fmt(diagonal.translation_rms_mm) + " mm and " + fmt(diagonal.rotation_rms_deg, 4) +
      " deg, and robust would beat that 'bound' (" +
      fmt(rms(robust_ours.trans_mm) / diagonal.translation_rms_mm, 2) + "x, " +
      fmt(rms(robust_ours.rot_deg) / diagonal.rotation_rms_deg, 2) + "x).");
  rep.notes.push_back(
      verdict(gt <= 1.3 && gr <= 1.3 && rms(robust_gross.trans_mm) < rms(svd_gross.trans_mm)) +
      ": robust + " + ol_name +
      " with the paper's four gross errors within 1.3x of the clean CRLB and better than svd: "
      "translation " +
      fmt(gt, 2) + "x, rotation " + fmt(gr, 2) + "x (svd " +
      fmt(rep.summary["gross_svd_crlb_ratio_translation"], 2) + "x).");
  rep.notes.push_back(verdict(eb >= 3.0) + ": ē at least 3x below the paper's pipeline: " +
                      fmt(rep.summary["ebar_paper_pipeline_mm"]) + " mm (interpolate + svd) vs " +
                      fmt(rep.summary["ebar_ours_mm"]) + " mm (" + ol_name + " + robust), " +
                      fmt(eb, 2) + "x.");
  rep.notes.push_back(
      "What the lookup's bias alone (no noise, exact touches) does to robust's camera->end: " +
      fmt(rep.summary["bias_floor_translation_plane_mm"]) + " mm with plane, " +
      fmt(floor_of("plane+range", false)) + " mm and " + fmt(floor_of("plane+range", true), 4) +
      " deg with plane+range, against a noise-only bound of " +
      fmt(clean_bound.translation_rms_mm) + " mm and " + fmt(clean_bound.rotation_rms_deg, 4) +
      " deg. The plane's bias is the simulated TOF's systematic range error (wiggling, 2 mm at "
      "a 375 mm period, and the amplitude-dependent bias), which the range calibration removes "
      "but for its own estimation error (docs/bench.md).");
  {
    const Acc& ml = get("clean", ol, "ml-noise-model");
    rep.notes.push_back("The ML estimator that knows the measured noise model reaches " +
                        fmt(rms(ml.trans_mm) / clean_bound.translation_rms_mm, 2) +
                        "x (translation) and " +
                        fmt(rms(ml.rot_deg) / clean_bound.rotation_rms_deg, 2) +
                        "x (rotation) of the " + ol_name + " bound on the same captures.");
  }
  rep.notes.push_back("Peaches (Table 5): median centre error " +
                      fmt(rep.summary["peach_median_error_mm"], 2) +
                      " mm with the range calibration, " +
                      fmt(rep.summary["peach_median_error_uncorrected_mm"], 2) + " mm without.");

  // ---- Plots ----
  {
    std::vector<Series> ebar, trans;
    for (SolverMethod m : kFig7) {
      Series se{std::string(to_string(m)), {}, {}}, st = se;
      for (int n = 0; n <= 4; ++n) {
        const Acc& a =
            get(n == 0 ? "clean" : "gross" + std::to_string(n), ol, std::string(to_string(m)));
        se.x.push_back(n), se.y.push_back(mean(a.ebar));
        st.x.push_back(n), st.y.push_back(rms(a.trans_mm));
      }
      ebar.push_back(se), trans.push_back(st);
    }
    Series crlb{
        "CRLB (clean)", {0, 4}, {clean_bound.translation_rms_mm, clean_bound.translation_rms_mm}};
    trans.push_back(crlb);
    rep.svgs["fig7_ebar.svg"] =
        line_chart_svg("Fig. 7: ē vs corrupted touch points (" + ol_name + ")",
                       "corrupted touch points", "ē (mm)", ebar);
    rep.svgs["fig7_translation_error.svg"] = line_chart_svg(
        "Fig. 7: camera->end translation error vs corrupted touch points (" + ol_name + ")",
        "corrupted touch points", "RMS translation error (mm)", trans);
  }
  {
    std::vector<std::string> cats;
    for (int k : touched) cats.push_back("touch " + std::to_string(k));
    std::vector<Series> series;
    for (const auto& [m, cond, label] :
         std::vector<std::tuple<std::string, std::string, std::string>>{
             {"svd", "fig8-clean", "svd, normal"},
             {"svd", "fig8-gross", "svd, interference"},
             {"danish-svd", "fig8-gross", "danish-svd, interf."},
             {"robust", "fig8-gross", "robust, interference"}}) {
      Series s{label, {}, {}};
      const Acc& a = get(cond, ol, m);
      for (int k : touched) {
        const auto it = a.per_touch.find(k);
        s.y.push_back(it == a.per_touch.end() ? std::nan("") : mean(it->second));
      }
      series.push_back(s);
    }
    rep.svgs["fig8_residual_per_point.svg"] = bar_chart_svg(
        "Fig. 8: mean |e| per touch point, (10,10,10) mm on circle " + std::to_string(touched[2]),
        "mean |e| (mm)", cats, series);
  }
  {
    std::vector<Series> series;
    for (int l = 0; l < kLookupCount; ++l) {
      for (int axis : {0, 2}) {
        Series s{lookup_name(l) + (axis == 0 ? " σx" : " σz"), {}, {}};
        std::vector<std::pair<double, double>> pts;
        for (const std::string set : {"close", "far"})
          for (const LookupStats& st : lookup_stats[set][l])
            pts.emplace_back(st.distance_mm, st.sigma()[axis]);
        std::sort(pts.begin(), pts.end());
        for (const auto& [d, v] : pts) s.x.push_back(d), s.y.push_back(v);
        series.push_back(s);
      }
    }
    rep.svgs["lookup_error_vs_distance.svg"] =
        line_chart_svg("Camera point error vs camera distance", "distance to board (mm)",
                       "σ of the looked-up centre (mm)", series);
    std::vector<Series> solve_series;
    for (int l = 0; l < kLookupCount; ++l)
      for (const std::string m : {"svd", "robust"}) {
        Series s{lookup_name(l) + " + " + m, {}, {}};
        for (const std::string set : {"close", "far"}) {
          const Acc& a = get(set == "far" ? "far" : "clean", l, m);
          double d = 0;
          for (const LookupStats& st : lookup_stats[set][l]) d += st.distance_mm;
          s.x.push_back(d / lookup_stats[set][l].size());
          s.y.push_back(rms(a.trans_mm));
        }
        solve_series.push_back(s);
      }
    rep.svgs["error_vs_distance.svg"] =
        line_chart_svg("camera->end translation error vs mean camera distance",
                       "mean distance to board (mm)", "RMS translation error (mm)", solve_series);
  }
  rep.seconds = seconds_since(start);
  return rep;
}

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("--out: cannot write " + path.string());
  f << text;
  if (!f) throw std::runtime_error("--out: failed writing " + path.string());
}

}  // namespace

void write_bench_report(const BenchReport& report, const BenchOptions& options) {
  const std::filesystem::path dir = options.out / "results";
  std::filesystem::create_directories(dir);
  std::ostringstream md;
  md << "# Results: the paper's experiments on the simulator\n\n"
     << "Generated by `" << options.command << "` (" << options.trials << " seeded trials, seed "
     << options.seed << ", " << fmt(report.seconds, 0)
     << " s). Do not edit: rerun the command. The method is described in docs/bench.md.\n\n"
     << "## Targets\n\n";
  for (const std::string& n : report.notes) md << "- " << n << "\n";
  md << "\n";
  for (const Table& t : report.tables) {
    md << "## " << t.title << "\n\n|";
    for (const std::string& h : t.header) md << " " << h << " |";
    md << "\n|";
    for (std::size_t i = 0; i < t.header.size(); ++i) md << " --- |";
    md << "\n";
    for (const auto& row : t.rows) {
      md << "|";
      for (const std::string& c : row) md << " " << c << " |";
      md << "\n";
    }
    md << "\n";
    if (!t.note.empty()) md << t.note << "\n\n";
    md << "CSV: [results/" << t.id << ".csv](results/" << t.id << ".csv)\n\n";
    std::ostringstream csv;
    for (std::size_t i = 0; i < t.header.size(); ++i)
      csv << (i ? "," : "") << csv_cell(t.header[i]);
    csv << "\n";
    for (const auto& row : t.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) csv << (i ? "," : "") << csv_cell(row[i]);
      csv << "\n";
    }
    write_file(dir / (t.id + ".csv"), csv.str());
  }
  md << "## Plots\n\n";
  for (const auto& [name, svg] : report.svgs) {
    md << "![" << name << "](results/" << name << ")\n\n";
    write_file(dir / name, svg);
  }
  write_file(options.out / "results.md", md.str());
}

}  // namespace handeye::experiment
