#include "handeye/core/range_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <utility>

#include "handeye/core/depth_cloud.hpp"

namespace handeye {

namespace {

constexpr double kRangeTableStep = 0.25;  // mm; s changes < 0.05 mm/mm, so < 0.01 mm error
constexpr int kAmplitudeTableSize = 2048;
constexpr int kFixedPointSteps = 2;  // apply(): steps from the measured to the corrected range

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument(what);
}

std::string fmt(double v, int precision = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

// Uniform cubic B-spline basis on segment j at local coordinate u in [0, 1]: the weights of
// control values j .. j+3.
std::array<double, 4> bspline_basis(double u) {
  const double u2 = u * u, u3 = u2 * u, w = 1 - u;
  return {w * w * w / 6, (3 * u3 - 6 * u2 + 4) / 6, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6, u3 / 6};
}

// Segment and local coordinate of a (clamped) position on `segments` equal segments over [lo, hi].
std::pair<int, double> locate(double x, double lo, double hi, int segments) {
  const double t = std::clamp((x - lo) / (hi - lo), 0.0, 1.0) * segments;
  const int j = std::min(static_cast<int>(t), segments - 1);
  return {j, t - j};
}

}  // namespace

// ---- The model ----

RangeCalibration::RangeCalibration(double range_min_mm, double range_max_mm,
                                   std::vector<double> range_coefficients, double amplitude_min,
                                   double amplitude_max, std::vector<double> amplitude_values,
                                   double amplitude_reference_mm, double amplitude_falloff_exponent)
    : range_min_(range_min_mm),
      range_max_(range_max_mm),
      amplitude_min_(amplitude_min),
      amplitude_max_(amplitude_max),
      amplitude_reference_(amplitude_reference_mm),
      falloff_(amplitude_falloff_exponent),
      range_coefficients_(std::move(range_coefficients)),
      amplitude_values_(std::move(amplitude_values)) {
  if (!(std::isfinite(range_min_) && std::isfinite(range_max_) && range_min_ > 0 &&
        range_max_ > range_min_))
    bad("range calibration: range span must satisfy 0 < range_min_mm < range_max_mm");
  if (range_coefficients_.size() < 4)
    bad("range calibration: range_coefficients needs at least 4 values (one cubic segment)");
  if (!(std::isfinite(amplitude_min_) && std::isfinite(amplitude_max_) &&
        amplitude_max_ > amplitude_min_))
    bad("range calibration: amplitude span must satisfy amplitude_min < amplitude_max");
  if (amplitude_values_.size() < 2)
    bad("range calibration: amplitude_values needs at least 2 knots");
  if (!(std::isfinite(amplitude_reference_) && amplitude_reference_ > 0))
    bad("range calibration: amplitude_reference_mm must be positive");
  if (!std::isfinite(falloff_)) bad("range calibration: amplitude_falloff_exponent must be finite");
  for (double c : range_coefficients_)
    if (!std::isfinite(c)) bad("range calibration: range_coefficients must be finite");
  for (double c : amplitude_values_)
    if (!std::isfinite(c)) bad("range calibration: amplitude_values must be finite");
  build_tables();
}

double RangeCalibration::range_term_mm(double range_mm) const {
  if (empty()) return 0.0;
  const int segments = static_cast<int>(range_coefficients_.size()) - 3;
  const auto [j, u] = locate(range_mm, range_min_, range_max_, segments);
  const auto b = bspline_basis(u);
  double s = 0;
  for (int i = 0; i < 4; ++i) s += b[i] * range_coefficients_[j + i];
  return s;
}

double RangeCalibration::amplitude_term_mm(double amplitude) const {
  if (empty()) return 0.0;
  const int segments = static_cast<int>(amplitude_values_.size()) - 1;
  const auto [k, f] = locate(amplitude, amplitude_min_, amplitude_max_, segments);
  return (1 - f) * amplitude_values_[k] + f * amplitude_values_[k + 1];
}

double RangeCalibration::error_mm(double range_mm, double amplitude) const {
  return range_term_mm(range_mm) + amplitude_term_mm(amplitude);
}

double RangeCalibration::normalized_amplitude(double intensity, double range_mm) const {
  return intensity * std::pow(range_mm / amplitude_reference_, falloff_);
}

std::vector<double> RangeCalibration::range_knots_mm() const {
  std::vector<double> k;
  const int segments = static_cast<int>(range_coefficients_.size()) - 3;
  for (int j = 0; j <= segments && !empty(); ++j)
    k.push_back(range_min_ + (range_max_ - range_min_) * j / segments);
  return k;
}

std::vector<double> RangeCalibration::amplitude_knots() const {
  std::vector<double> k;
  const int segments = static_cast<int>(amplitude_values_.size()) - 1;
  for (int j = 0; j <= segments && !empty(); ++j)
    k.push_back(amplitude_min_ + (amplitude_max_ - amplitude_min_) * j / segments);
  return k;
}

void RangeCalibration::build_tables() {
  const int n = static_cast<int>(std::ceil((range_max_ - range_min_) / kRangeTableStep)) + 1;
  range_table_.resize(n);
  falloff_table_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double r = std::min(range_min_ + i * kRangeTableStep, range_max_);
    range_table_[i] = static_cast<float>(range_term_mm(r));
    falloff_table_[i] = static_cast<float>(std::pow(r / amplitude_reference_, falloff_));
  }
  amplitude_table_.resize(kAmplitudeTableSize);
  for (int i = 0; i < kAmplitudeTableSize; ++i)
    amplitude_table_[i] = static_cast<float>(amplitude_term_mm(
        amplitude_min_ + (amplitude_max_ - amplitude_min_) * i / (kAmplitudeTableSize - 1)));
}

RangeCorrectionStats RangeCalibration::apply(Frame& frame) const {
  if (empty()) return {};
  return apply(frame, ray_table(frame.camera));
}

RangeCorrectionStats RangeCalibration::apply(Frame& frame, const cv::Mat& rays) const {
  RangeCorrectionStats stats;
  if (empty()) return stats;
  if (frame.depth.type() != CV_16UC1)
    bad("frame.depth: must be a 16-bit single-channel image (CV_16UC1), mm");
  if (frame.intensity.type() != CV_8UC1 || frame.intensity.size() != frame.depth.size())
    bad("frame.intensity: the range correction needs the 8-bit amplitude image (CV_8UC1) of the "
        "depth image's size");
  if (rays.type() != CV_64FC2 || rays.size() != frame.depth.size())
    bad("rays: must be ray_table(frame.camera), of the depth image's size");

  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat cloud(frame.depth.size(), CV_32FC3);
  const double inv_step = 1.0 / kRangeTableStep;
  const int last_r = static_cast<int>(range_table_.size()) - 1;
  const double a_scale = (kAmplitudeTableSize - 1) / (amplitude_max_ - amplitude_min_);
  double sum = 0;
  for (int v = 0; v < frame.depth.rows; ++v) {
    auto* d = frame.depth.ptr<std::uint16_t>(v);
    const auto* in = frame.intensity.ptr<std::uint8_t>(v);
    const auto* ray = rays.ptr<cv::Vec2d>(v);
    auto* out = cloud.ptr<cv::Vec3f>(v);
    for (int u = 0; u < frame.depth.cols; ++u) {
      if (d[u] == 0) {
        out[u] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      const double rx = ray[u][0], ry = ray[u][1];
      const double norm = std::sqrt(rx * rx + ry * ry + 1.0);
      const double range = d[u] * norm;
      // The model at a range: s there plus g of the amplitude normalized with it; whether the
      // range or the amplitude left the fitted span.
      bool range_out = false, amplitude_out = false;
      auto model = [&](double at) {
        const double t = (at - range_min_) * inv_step;
        int ri;
        double falloff;
        range_out = t < 0 || t > last_r;
        if (range_out) {
          ri = t < 0 ? 0 : last_r;
          // Beyond the span (often a whole background): std::pow per pixel would cost more than
          // the rest of the correction, so the usual exponents are multiplied out.
          const double x = at / amplitude_reference_;
          falloff = falloff_ == 1.0 ? x : falloff_ == 2.0 ? x * x : std::pow(x, falloff_);
        } else {
          ri = static_cast<int>(t + 0.5);
          falloff = falloff_table_[ri];
        }
        const double ta = (in[u] * falloff - amplitude_min_) * a_scale;
        int ai;
        amplitude_out = ta < 0 || ta > kAmplitudeTableSize - 1;
        if (amplitude_out)
          ai = ta < 0 ? 0 : kAmplitudeTableSize - 1;
        else
          ai = static_cast<int>(ta + 0.5);
        return range_table_[ri] + amplitude_table_[ai];
      };
      // e is a function of the true range (the fit's reference) and of the amplitude normalized
      // with it, so it is read at the corrected range: the fixed point of r = measured − e(r),
      // two steps from the measured range (each shrinks the error by |de/dr| <= ~0.05). Read at
      // the measured range, which is off by e itself (up to ~8 mm), the wiggling's slope and the
      // normalization left -0.021 to +0.077 mm per pose on the light print (simulated taught
      // poses; now -0.004 to +0.043 mm), which the plane lookup carried into the calibration.
      // The two extra reads cost ~1.5 ms per 640x480 frame (BM_RangeCorrection).
      double e = model(range);
      for (int step = 0; step < kFixedPointSteps; ++step) e = model(range - e);
      if (range_out) ++stats.range_clamped;
      if (amplitude_out) ++stats.amplitude_clamped;
      if (in[u] == 255) ++stats.saturated;
      const double z = (range - e) / norm;
      if (!(z >= 0.5)) {  // corrected to nothing: no measurement left
        d[u] = 0;
        out[u] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      d[u] = static_cast<std::uint16_t>(std::min(z + 0.5, 65535.0));
      out[u] =
          cv::Vec3f(static_cast<float>(z * rx), static_cast<float>(z * ry), static_cast<float>(z));
      sum += e;
      ++stats.corrected;
    }
  }
  frame.cloud = cloud;
  stats.mean_correction_mm = stats.corrected ? sum / stats.corrected : 0.0;
  return stats;
}

// ---- The samples ----

Eigen::Isometry3d board_pose_from_detection(const BoardDetection& detection, const BoardSpec& spec,
                                            const CameraModel& camera) {
  if (!detection.found) bad("detection: the board was not found (" + detection.error + ")");
  if (detection.circles.size() < 4)
    bad("detection: needs at least 4 ordered circles for the board pose, has " +
        std::to_string(detection.circles.size()));
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const DetectedCircle& c : detection.circles) {
    if (c.index < 0 || c.index >= spec.circle_count())
      bad("detection: circle index " + std::to_string(c.index) + " is not on the board");
    const Eigen::Vector3d o = spec.circle_center(c.index);
    object.emplace_back(o.x(), o.y(), o.z());
    image.emplace_back(c.center_px.x(), c.center_px.y());
  }
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const cv::Mat dist =
      (cv::Mat_<double>(1, 5) << camera.k1, camera.k2, camera.p1, camera.p2, camera.k3);
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, image, k, dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE))
    bad("detection: cv::solvePnP found no board pose");
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int a = 0; a < 3; ++a) {
    pose.translation()[a] = tvec.at<double>(a);
    for (int b = 0; b < 3; ++b) pose.linear()(a, b) = r.at<double>(a, b);
  }
  if (!pose.matrix().allFinite() || pose.translation().z() <= 0)
    bad("detection: cv::solvePnP gave no board pose in front of the camera");
  return pose;
}

std::vector<RangeSample> collect_range_samples(const Frame& frame,
                                               const Eigen::Isometry3d& board_to_camera,
                                               const BoardSpec& spec,
                                               const RangeCalibrationOptions& options,
                                               int capture) {
  if (frame.depth.type() != CV_16UC1) bad("frame.depth: must be CV_16UC1 (mm)");
  if (frame.intensity.type() != CV_8UC1 || frame.intensity.size() != frame.depth.size())
    bad("frame.intensity: must be CV_8UC1 of the depth image's size");
  const bool use_cloud = !frame.cloud.empty();
  if (use_cloud && (frame.cloud.type() != CV_32FC3 || frame.cloud.size() != frame.depth.size()))
    bad("frame.cloud: must be CV_32FC3 of the depth image's size, or empty");
  const CameraModel& cam = frame.camera;

  // The board outline's bounding box in the image.
  const Eigen::Vector2d lo = spec.extent_min(), hi = spec.extent_max();
  double u0 = cam.width, v0 = cam.height, u1 = -1, v1 = -1;
  for (const Eigen::Vector2d& c :
       {lo, hi, Eigen::Vector2d(lo.x(), hi.y()), Eigen::Vector2d(hi.x(), lo.y())}) {
    const auto p = cam.project(board_to_camera * Eigen::Vector3d(c.x(), c.y(), 0.0));
    if (!p) return {};  // a board corner behind the camera: no sensible capture
    u0 = std::min(u0, p->x()), v0 = std::min(v0, p->y());
    u1 = std::max(u1, p->x()), v1 = std::max(v1, p->y());
  }
  const int ub = std::max(0, static_cast<int>(std::floor(u0)));
  const int vb = std::max(0, static_cast<int>(std::floor(v0)));
  const int ue = std::min(cam.width - 1, static_cast<int>(std::ceil(u1)));
  const int ve = std::min(cam.height - 1, static_cast<int>(std::ceil(v1)));
  if (ue < ub || ve < vb) return {};
  // Even strides that leave about the wanted number of samples: the dark print (a fifth of the
  // board, and the noisier) at half the light print's stride, so it gets about a fifth of them.
  const double area = double(ue - ub + 1) * (ve - vb + 1);
  const int dark_stride = std::max(
      1, static_cast<int>(std::sqrt(0.35 * area / std::max(1, options.samples_per_capture))));

  const Eigen::Matrix3d rot = board_to_camera.linear();
  const Eigen::Vector3d normal = rot.col(2), origin = board_to_camera.translation();
  const double plane_offset = normal.dot(origin);
  const Eigen::Matrix3d to_board = rot.transpose();
  const double f = std::min(cam.fx, cam.fy);
  const bool dark_circles = spec.polarity == BoardPolarity::dark_on_light;
  const double half_line = spec.cross_line_width_mm / 2;

  std::vector<RangeSample> out;
  for (int v = vb; v <= ve; v += dark_stride) {
    const bool light_row = ((v - vb) / dark_stride) % 2 == 0;
    const auto* depth = frame.depth.ptr<std::uint16_t>(v);
    const auto* intensity = frame.intensity.ptr<std::uint8_t>(v);
    const auto* cloud = use_cloud ? frame.cloud.ptr<cv::Vec3f>(v) : nullptr;
    for (int u = ub; u <= ue; u += dark_stride) {
      const bool light_grid = light_row && ((u - ub) / dark_stride) % 2 == 0;
      if (depth[u] == 0 || intensity[u] == 255) continue;  // invalid, or amplitude saturated
      // The pixel's ray: from the cloud when it is there (no undistortion per pixel).
      Eigen::Vector3d ray;
      if (cloud && std::isfinite(cloud[u][2]) && cloud[u][2] > 0)
        ray = Eigen::Vector3d(cloud[u][0], cloud[u][1], cloud[u][2]) / cloud[u][2];
      else
        ray = cam.ray(Eigen::Vector2d(u, v));
      const double denom = normal.dot(ray);
      if (std::abs(denom) < 1e-9) continue;
      const double z = plane_offset / denom;
      if (!(z > 0)) continue;
      const double ray_norm = ray.norm();
      const double true_range = z * ray_norm;
      const Eigen::Vector3d b = to_board * (z * ray - origin);
      // A pixel covers about range / (f cos) mm of the board.
      const double footprint = true_range / (f * std::max(std::abs(denom) / ray_norm, 0.1));
      const double border = options.border_margin_px * footprint;
      if (b.x() < lo.x() + border || b.x() > hi.x() - border || b.y() < lo.y() + border ||
          b.y() > hi.y() - border)
        continue;
      // The nearest circle rim (the 3x3 neighbourhood: the origin circle is larger).
      const int col = static_cast<int>(std::lround(b.x() / spec.spacing_mm));
      const int row = static_cast<int>(std::lround(b.y() / spec.spacing_mm));
      double rim = std::numeric_limits<double>::infinity();  // signed: < 0 inside
      Eigen::Vector2d offset = Eigen::Vector2d::Zero();
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = row + dr, cc = col + dc;
          if (rr < 0 || cc < 0 || rr >= spec.rows || cc >= spec.cols) continue;
          const int k = rr * spec.cols + cc;
          const Eigen::Vector2d o = b.head<2>() - spec.circle_center(k).head<2>();
          const double s = o.norm() - spec.circle_diameter(k) / 2;
          if (s < rim) rim = s, offset = o;
        }
      const double margin = options.edge_margin_px * footprint;
      if (std::abs(rim) < margin) continue;
      const bool inside = rim < 0;
      const bool is_dark = inside == dark_circles;
      if (!is_dark && !light_grid) continue;
      // The cross inside each circle: lines along both diagonals (board_layout.hpp).
      if (inside && spec.cross) {
        const double da = std::abs(offset.x() + offset.y()) * M_SQRT1_2;
        const double db = std::abs(offset.x() - offset.y()) * M_SQRT1_2;
        if (std::min(da, db) < half_line + margin) continue;
      }
      double measured;
      if (cloud && std::isfinite(cloud[u][2]))
        measured = std::sqrt(double(cloud[u][0]) * cloud[u][0] + double(cloud[u][1]) * cloud[u][1] +
                             double(cloud[u][2]) * cloud[u][2]);
      else
        measured = depth[u] * ray_norm;
      RangeSample s;
      s.range_mm = true_range;
      // The amplitude as a 3x3 mean (the samples keep 2 px from print edges): its noise would
      // otherwise flatten the fitted g (errors in the regressor), as on the dark print.
      int isum = 0, icount = 0;
      bool saturated = false;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= cam.width || vv >= cam.height) continue;
          const int value = frame.intensity.at<std::uint8_t>(vv, uu);
          saturated |= value == 255;
          isum += value;
          ++icount;
        }
      if (saturated) continue;
      s.amplitude =
          double(isum) / icount *
          std::pow(true_range / options.amplitude_reference_mm, options.amplitude_falloff_exponent);
      s.residual_mm = measured - true_range;
      s.dark = is_dark;
      s.capture = capture;
      out.push_back(s);
    }
  }
  return out;
}

// ---- The fit ----

namespace {

void check_options(const RangeCalibrationOptions& o) {
  if (!(std::isfinite(o.range_knot_spacing_mm) && o.range_knot_spacing_mm > 0))
    bad("options.range_knot_spacing_mm: must be positive");
  if (o.amplitude_knots < 2) bad("options.amplitude_knots: must be at least 2");
  if (!(std::isfinite(o.amplitude_reference_mm) && o.amplitude_reference_mm > 0))
    bad("options.amplitude_reference_mm: must be positive");
  if (!std::isfinite(o.amplitude_falloff_exponent))
    bad("options.amplitude_falloff_exponent: must be finite");
  if (o.samples_per_capture < 1) bad("options.samples_per_capture: must be positive");
  if (!(o.edge_margin_px >= 0) || !(o.border_margin_px >= 0))
    bad("options.edge_margin_px, border_margin_px: must not be negative");
  if (!(o.outlier_sigmas > 0)) bad("options.outlier_sigmas: must be positive");
  if (!(o.smoothness >= 0) || !(o.ridge >= 0))
    bad("options.smoothness, ridge: must not be negative");
  if (o.min_captures < 1) bad("options.min_captures: must be at least 1");
  if (o.min_samples < 1) bad("options.min_samples: must be at least 1");
}

double percentile(std::vector<double> v, double p) {
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

double median_abs(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  for (double& x : v) x = std::abs(x);
  return percentile(std::move(v), 0.5);
}

// Weighted RMS over cells (25 mm of range x one amplitude knot) of the cells' mean value.
double binned_rms(const std::vector<RangeSample>& s, const std::vector<double>& value,
                  const std::vector<char>& keep, double range_lo, double a_lo, double a_step) {
  std::map<std::pair<int, int>, std::pair<double, int>> cells;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!keep[i]) continue;
    const std::pair<int, int> cell{static_cast<int>((s[i].range_mm - range_lo) / 25.0),
                                   static_cast<int>(std::lround((s[i].amplitude - a_lo) / a_step))};
    cells[cell].first += value[i];
    ++cells[cell].second;
  }
  double sum = 0;
  int n = 0;
  for (const auto& [cell, acc] : cells) {
    if (acc.second < 20) continue;
    const double m = acc.first / acc.second;
    sum += acc.second * m * m;
    n += acc.second;
  }
  return n ? std::sqrt(sum / n) : std::nan("");
}

}  // namespace

RangeCalibrationFit fit_range_model(const std::vector<RangeSample>& samples,
                                    const RangeCalibrationOptions& options) {
  check_options(options);
  if (static_cast<int>(samples.size()) < options.min_samples)
    bad("samples: " + std::to_string(samples.size()) + " valid board samples, need at least " +
        std::to_string(options.min_samples) +
        " (is the board in view with valid depth, away from the image border?)");
  for (const RangeSample& s : samples)
    if (!(std::isfinite(s.range_mm) && s.range_mm > 0 && std::isfinite(s.amplitude) &&
          std::isfinite(s.residual_mm)))
      bad("samples: a sample has a non-finite or non-positive range, amplitude or residual");

  // Spans: all sampled ranges; amplitudes without the extreme 0.1% tails (noise).
  double r_lo = samples[0].range_mm, r_hi = r_lo;
  std::vector<double> amps;
  amps.reserve(samples.size());
  for (const RangeSample& s : samples) {
    r_lo = std::min(r_lo, s.range_mm), r_hi = std::max(r_hi, s.range_mm);
    amps.push_back(s.amplitude);
  }
  if (r_hi - r_lo < 1.0) r_lo -= 0.5, r_hi += 0.5;
  double a_lo = percentile(amps, 0.001), a_hi = percentile(amps, 0.999);
  if (a_hi - a_lo < 1e-6) a_lo -= 0.5, a_hi += 0.5;
  const int segments =
      std::max(1, static_cast<int>(std::ceil((r_hi - r_lo) / options.range_knot_spacing_mm)));
  const int ns = segments + 3, knots = options.amplitude_knots, ng = knots - 1;
  const int np = ns + ng;
  const double a_step = (a_hi - a_lo) / (knots - 1);

  // Per sample: its four spline weights and two hat weights (the top hat is the gauge, fixed 0).
  struct Row {
    int j, k;
    std::array<double, 4> b;
    double f;
  };
  std::vector<Row> rows(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto [j, u] = locate(samples[i].range_mm, r_lo, r_hi, segments);
    const auto [k, f] = locate(samples[i].amplitude, a_lo, a_hi, knots - 1);
    rows[i] = {j, k, bspline_basis(u), f};
  }
  auto model = [&](const Eigen::VectorXd& x, std::size_t i) {
    const Row& r = rows[i];
    double e = 0;
    for (int q = 0; q < 4; ++q) e += r.b[q] * x[r.j + q];
    if (r.k < ng) e += (1 - r.f) * x[ns + r.k];
    if (r.k + 1 < ng) e += r.f * x[ns + r.k + 1];
    return e;
  };

  std::vector<double> weight(samples.size(), 1.0);
  std::vector<char> keep(samples.size(), 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(np);
  for (int pass = 0; pass < 3; ++pass) {
    if (pass > 0) {
      // Robust σ per amplitude knot (the noise grows as the return darkens), then weights and
      // the outlier cut from the previous pass's residuals.
      std::vector<std::vector<double>> by_bin(knots);
      std::vector<double> all;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const double r = samples[i].residual_mm - model(x, i);
        const int bin = static_cast<int>(std::lround((samples[i].amplitude - a_lo) / a_step));
        by_bin[std::clamp(bin, 0, knots - 1)].push_back(r);
        all.push_back(r);
      }
      const double sigma_all = std::max(1e-3, 1.4826 * median_abs(all));
      std::vector<double> sigma(knots, sigma_all);
      for (int b = 0; b < knots; ++b)
        if (by_bin[b].size() >= 30) sigma[b] = std::max(1e-3, 1.4826 * median_abs(by_bin[b]));
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const int bin = std::clamp(
            static_cast<int>(std::lround((samples[i].amplitude - a_lo) / a_step)), 0, knots - 1);
        const double r = samples[i].residual_mm - model(x, i);
        keep[i] = std::abs(r) <= options.outlier_sigmas * sigma[bin];
        weight[i] = 1.0 / (sigma[bin] * sigma[bin]);
      }
    }
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(np, np);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(np);
    double total = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!keep[i]) continue;
      const Row& r = rows[i];
      std::array<int, 6> idx{};
      std::array<double, 6> val{};
      int n = 0;
      for (int q = 0; q < 4; ++q) idx[n] = r.j + q, val[n++] = r.b[q];
      if (r.k < ng) idx[n] = ns + r.k, val[n++] = 1 - r.f;
      if (r.k + 1 < ng) idx[n] = ns + r.k + 1, val[n++] = r.f;
      const double w = weight[i];
      for (int p = 0; p < n; ++p) {
        rhs[idx[p]] += w * val[p] * samples[i].residual_mm;
        for (int q = 0; q < n; ++q) a(idx[p], idx[q]) += w * val[p] * val[q];
      }
      total += w;
    }
    if (!(total > 0)) bad("samples: every sample was rejected as an outlier");
    // Second differences of the spline's control values (smooth in the range).
    const double lambda = options.smoothness * total / np;
    auto penalize = [&](std::array<int, 3> idx) {
      const double c[3] = {1, -2, 1};
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          if (idx[p] >= 0 && idx[q] >= 0) a(idx[p], idx[q]) += lambda * c[p] * c[q];
    };
    for (int i = 0; i + 2 < ns; ++i) penalize({i, i + 1, i + 2});
    // g: first differences, so knots without data (between the dark and the light print)
    // follow the straight line between their neighbours with data.
    for (int i = 0; i + 1 < knots; ++i) {
      const int p = ns + i, q = i + 1 < ng ? ns + i + 1 : -1;
      a(p, p) += lambda;
      if (q >= 0) a(q, q) += lambda, a(p, q) -= lambda, a(q, p) -= lambda;
    }
    a.diagonal().array() += options.ridge * total / np;
    x = a.ldlt().solve(rhs);
    if (!x.allFinite()) bad("samples: the least-squares system is singular");
  }

  std::vector<double> coef(x.data(), x.data() + ns);
  std::vector<double> g(x.data() + ns, x.data() + np);
  g.push_back(0.0);
  RangeCalibrationFit fit;
  fit.calibration =
      RangeCalibration(r_lo, r_hi, coef, a_lo, a_hi, g, options.amplitude_reference_mm,
                       options.amplitude_falloff_exponent);
  std::vector<double> before(samples.size()), after(samples.size());
  double sb = 0, sa = 0;
  int cap_max = 0;
  for (const RangeSample& s : samples) cap_max = std::max(cap_max, s.capture);
  fit.samples_per_capture.assign(cap_max + 1, 0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    before[i] = samples[i].residual_mm;
    after[i] = before[i] - fit.calibration.error_mm(samples[i].range_mm, samples[i].amplitude);
    if (!keep[i]) {
      ++fit.outliers;
      continue;
    }
    ++fit.samples;
    ++fit.samples_per_capture[samples[i].capture];
    (samples[i].dark ? fit.dark_samples : fit.light_samples)++;
    sb += before[i] * before[i];
    sa += after[i] * after[i];
  }
  fit.rms_before_mm = std::sqrt(sb / fit.samples);
  fit.rms_after_mm = std::sqrt(sa / fit.samples);
  fit.binned_rms_before_mm = binned_rms(samples, before, keep, r_lo, a_lo, a_step);
  fit.binned_rms_after_mm = binned_rms(samples, after, keep, r_lo, a_lo, a_step);
  fit.captures_used = 0;
  for (int n : fit.samples_per_capture) fit.captures_used += n > 0;
  return fit;
}

RangeCalibrationFit fit_range_calibration(const std::vector<RangeCalibrationCapture>& captures,
                                          const BoardSpec& spec,
                                          const RangeCalibrationOptions& options) {
  check_options(options);
  if (const auto errors = spec.validate(); !errors.empty()) bad("board: " + errors.front());
  std::vector<RangeSample> samples;
  std::vector<std::string> warnings;
  int usable = 0;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    const std::string name = "captures[" + std::to_string(i) + "]";
    if (!captures[i].frame || !captures[i].detection) bad(name + ": frame or detection missing");
    const BoardDetection& det = *captures[i].detection;
    if (!det.found) {
      warnings.push_back(name + ": skipped, board not detected (" + det.error + ")");
      continue;
    }
    const Eigen::Isometry3d pose = board_pose_from_detection(det, spec, captures[i].frame->camera);
    std::vector<RangeSample> s =
        collect_range_samples(*captures[i].frame, pose, spec, options, static_cast<int>(i));
    if (s.empty()) {
      warnings.push_back(name + ": skipped, no valid depth on the board");
      continue;
    }
    ++usable;
    samples.insert(samples.end(), s.begin(), s.end());
  }
  if (usable < options.min_captures)
    bad("captures: " + std::to_string(usable) + " usable board capture(s) of " +
        std::to_string(captures.size()) + ", need at least " +
        std::to_string(options.min_captures) + " (the board found, with valid depth on it)" +
        (warnings.empty() ? "" : "; " + warnings.front()));
  RangeCalibrationFit fit = fit_range_model(samples, options);
  fit.warnings = std::move(warnings);
  return fit;
}

std::string RangeCalibrationFit::report() const {
  const RangeCalibration& c = calibration;
  std::string out = "range calibration: " + std::to_string(samples) + " samples (" +
                    std::to_string(light_samples) + " light, " + std::to_string(dark_samples) +
                    " dark) from " + std::to_string(captures_used) + " captures, " +
                    std::to_string(outliers) + " outliers dropped\n";
  out += "  residual RMS " + fmt(rms_before_mm, 2) + " -> " + fmt(rms_after_mm, 2) +
         " mm (noise included); binned systematic RMS " + fmt(binned_rms_before_mm, 2) + " -> " +
         fmt(binned_rms_after_mm, 2) + " mm\n";
  out += "  fitted spans: range " + fmt(c.range_min_mm(), 0) + "-" + fmt(c.range_max_mm(), 0) +
         " mm, amplitude " + fmt(c.amplitude_min(), 1) + "-" + fmt(c.amplitude_max(), 1) +
         " (intensity x (range/" + fmt(c.amplitude_reference_mm(), 0) + " mm)^" +
         fmt(c.amplitude_falloff_exponent(), 2) +
         "); outside them the end values are used (clamped), not extrapolated\n";
  out += "  s(range) at the knots (mm):";
  for (double r : c.range_knots_mm()) out += " " + fmt(r, 0) + ":" + fmt(c.range_term_mm(r), 2);
  out += "\n  g(amplitude) at the knots (mm):";
  for (double a : c.amplitude_knots())
    out += " " + fmt(a, 1) + ":" + fmt(c.amplitude_term_mm(a), 2);
  out += "\n";
  for (const std::string& w : warnings) out += "  " + w + "\n";
  return out;
}

}  // namespace handeye
