#include "handeye/core/point_lookup.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace handeye {
namespace {

bool valid(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0;
}

// One Gauss-Newton step of the plane through the samples within `band` of the plane (n, d),
// in the TOF camera's own error model: a sample is exact in its pixel's ray direction and noisy
// only along that ray (range), so the fit minimizes the depth residuals z - z(plane), not the
// orthogonal distances. The orthogonal fit (smallest principal axis) treats the ray noise as if
// it were isotropic and tilts the plane toward the camera's view by about σ²·sin(2·tilt)/(2·s²)
// (s² the samples' spread on the board): 0.2-0.5 deg, hence up to 0.5 mm at the board's corners,
// on the simulated sensor with its systematic errors switched off.
// Plane as w·x = 1 (w = n/d): a sample with ray r = x/z lies at depth z(w) = 1/(w·r), and
// ∂z/∂w = -z(w)²·r. The normal points away from the camera (+z side). Returns the number of
// samples used, and their orthogonal distances to the new plane in `res`.
// `w_covariance`, when given, gets the sandwich (JᵀJ)⁻¹·(Σ r_i² J_iJ_iᵀ)·(JᵀJ)⁻¹·k/(k − 3) at the
// old plane: the TOF's depth noise is not the same everywhere (it grows where the return is weak:
// dark print, the vignetted image corners), and σ̂²·(JᵀJ)⁻¹ would take it for uniform and understate
// the tilt's uncertainty when the noisy samples sit at the region's edges.
std::size_t fit_plane_in_band(const std::vector<Eigen::Vector3d>& pts, double band,
                              Eigen::Vector3d& n, double& d, std::vector<double>& res,
                              Eigen::Matrix3d* w_covariance) {
  if (!(std::abs(d) > 1e-9)) return 0;
  const Eigen::Vector3d w = n / d;
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
  Eigen::Matrix3d meat = Eigen::Matrix3d::Zero();
  std::size_t k = 0;
  // A sample counts when it lies in the band and its ray meets the plane in front of the camera.
  auto used = [&](const Eigen::Vector3d& p) {
    return std::abs(n.dot(p) - d) < band && w.dot(p) > 0;
  };
  for (const auto& p : pts)
    if (used(p)) {
      const Eigen::Vector3d r = p / p.z();
      const double z = 1.0 / w.dot(r);
      const Eigen::Vector3d j = -z * z * r;
      jtj.selfadjointView<Eigen::Upper>().rankUpdate(j);
      jtr += j * (p.z() - z);
      if (w_covariance)
        meat.selfadjointView<Eigen::Upper>().rankUpdate(j, (p.z() - z) * (p.z() - z));
      ++k;
    }
  if (k < 4) return 0;
  const auto ldlt = jtj.selfadjointView<Eigen::Upper>().ldlt();
  const Eigen::Vector3d step = ldlt.solve(jtr);
  if (w_covariance) {
    const Eigen::Matrix3d bread = ldlt.solve(Eigen::Matrix3d::Identity());
    *w_covariance = static_cast<double>(k) / static_cast<double>(k - 3) * bread *
                    meat.selfadjointView<Eigen::Upper>().toDenseMatrix() * bread;
  }
  const Eigen::Vector3d w_new = w + step;
  const double norm = w_new.norm();
  if (!(norm > 0) || !std::isfinite(norm)) return 0;
  Eigen::Vector3d n_new = w_new / norm;
  double d_new = 1.0 / norm;
  if (n_new.z() < 0) {
    n_new = -n_new;
    d_new = -d_new;
  }
  res.clear();
  for (const auto& p : pts)
    if (used(p)) res.push_back(std::abs(n_new.dot(p) - d_new));
  n = n_new;
  d = d_new;
  return k;
}

// Median of v; reorders it.
double median_abs(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

std::string_view to_string(LookupMethod method) {
  return method == LookupMethod::interpolate ? "interpolate" : "plane";
}

std::optional<LookupMethod> parse_lookup_method(std::string_view text) {
  if (text == "interpolate") return LookupMethod::interpolate;
  if (text == "plane") return LookupMethod::plane;
  return std::nullopt;
}

PointLookup interpolate_point(const cv::Mat& cloud, const Eigen::Vector2d& pixel) {
  PointLookup out;
  if (cloud.type() != CV_32FC3) {
    out.error = "cloud: must be CV_32FC3";
    return out;
  }
  const int u0 = static_cast<int>(std::floor(pixel.x())),
            v0 = static_cast<int>(std::floor(pixel.y()));
  const double fu = pixel.x() - u0, fv = pixel.y() - v0;
  // Each neighbour weighs the area of the sub-pixel rectangle opposite it.
  const int du[4] = {0, 1, 0, 1}, dv[4] = {0, 0, 1, 1};
  const double w[4] = {(1 - fu) * (1 - fv), fu * (1 - fv), (1 - fu) * fv, fu * fv};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double wsum = 0;
  for (int i = 0; i < 4; ++i) {
    const int u = u0 + du[i], v = v0 + dv[i];
    if (u < 0 || v < 0 || u >= cloud.cols || v >= cloud.rows || w[i] <= 0) continue;
    const cv::Vec3f p = cloud.at<cv::Vec3f>(v, u);
    if (!valid(p)) continue;
    sum += w[i] * Eigen::Vector3d(p[0], p[1], p[2]);
    wsum += w[i];
  }
  if (wsum <= 1e-9) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "no valid depth at the four pixels around (%.2f, %.2f)",
                  pixel.x(), pixel.y());
    out.error = buf;
    return out;
  }
  out.point = sum / wsum;
  return out;
}

std::optional<BoardPlane> fit_board_plane(const cv::Mat& cloud, const BoardDetection& board,
                                          const PlaneFitOptions& options, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<BoardPlane> {
    if (error) *error = why;
    return std::nullopt;
  };
  if (cloud.type() != CV_32FC3) return fail("cloud: must be CV_32FC3");
  if (board.circles.size() < 3) return fail("plane: fewer than three circles");
  // Board region: the circle grid's rectangle on the board, grown by `dilation_spacing` but kept
  // `edge_margin_mm` inside the board's edge (its pixels mix the board with what lies behind it,
  // which biases the plane within the inlier band), mapped into the image by the detection's
  // homography and drawn into a mask of its bounding box only, not of the whole image.
  const BoardSpec& spec = board.spec;
  Eigen::Vector2d lo = spec.circle_center(0).head<2>(), hi = lo;
  for (int k = 1; k < spec.circle_count(); ++k) {
    lo = lo.cwiseMin(spec.circle_center(k).head<2>());
    hi = hi.cwiseMax(spec.circle_center(k).head<2>());
  }
  const double grow = options.dilation_spacing * spec.spacing_mm;
  lo = (lo.array() - grow).max(spec.extent_min().array() + options.edge_margin_mm);
  hi = (hi.array() + grow).min(spec.extent_max().array() - options.edge_margin_mm);
  std::vector<cv::Point> grown;
  for (const Eigen::Vector2d& corner :
       {lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())}) {
    const Eigen::Vector3d q = board.board_to_image * corner.homogeneous();
    if (!(q.z() > 0)) return fail("plane: the board region does not project into the image");
    grown.emplace_back(static_cast<int>(std::lround(q.x() / q.z())),
                       static_cast<int>(std::lround(q.y() / q.z())));
  }
  const cv::Rect box = cv::boundingRect(grown) & cv::Rect(0, 0, cloud.cols, cloud.rows);
  if (box.empty()) return fail("plane: the board region lies outside the depth image");
  for (cv::Point& q : grown) q -= box.tl();
  // Reused per thread: a fresh mask every frame costs page faults (see circle_detection.cpp).
  thread_local cv::Mat mask;
  mask.create(box.size(), CV_8UC1);
  mask.setTo(cv::Scalar(0));
  cv::fillConvexPoly(mask, grown, cv::Scalar(255));
  if (options.exclude_circles)
    for (const auto& c : board.circles)
      cv::ellipse(mask,
                  cv::RotatedRect(cv::Point2f(static_cast<float>(c.ellipse_center_px.x() - box.x),
                                              static_cast<float>(c.ellipse_center_px.y() - box.y)),
                                  cv::Size2f(static_cast<float>(c.major_px * 1.2 + 2),
                                             static_cast<float>(c.minor_px * 1.2 + 2)),
                                  static_cast<float>(c.angle_rad * 180.0 / M_PI)),
                  cv::Scalar(0), cv::FILLED);
  const int area = cv::countNonZero(mask);
  const int stride =
      std::max(1, static_cast<int>(std::ceil(std::sqrt(area / double(options.max_samples)))));
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<std::size_t>(options.max_samples) + 64);
  // The sampling grid is fixed in image coordinates (rows at multiples of the stride, each row
  // shifted by one more pixel), whatever the box.
  for (int y = (box.y + stride - 1) / stride * stride; y < box.y + box.height; y += stride) {
    const uchar* m = mask.ptr<uchar>(y - box.y);
    const cv::Vec3f* p = cloud.ptr<cv::Vec3f>(y);
    const int shift = (y / stride) % stride;
    for (int x = box.x + ((shift - box.x) % stride + stride) % stride; x < box.x + box.width;
         x += stride)
      if (m[x - box.x] && valid(p[x])) pts.emplace_back(p[x][0], p[x][1], p[x][2]);
  }
  if (pts.size() < 30) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "plane: only %zu valid depth samples on the board region (need 30)", pts.size());
    return fail(buf);
  }
  // RANSAC with a fixed seed: the same frame gives the same plane. Hypotheses are scored on an
  // evenly strided subset of ~kScored samples (ranking planes needs hundreds, not thousands), and
  // the loop stops once the best inlier fraction w makes a missed all-inlier triple less likely
  // than 1e-6 (iterations >= log(1e-6) / log(1 - w³)), capped at ransac_iterations: the same
  // breakdown point as running the cap, fewer iterations on a clean board.
  constexpr std::size_t kScored = 300;
  const std::size_t score_stride = std::max<std::size_t>(1, pts.size() / kScored);
  const int scored = static_cast<int>((pts.size() + score_stride - 1) / score_stride);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0;
  int best_count = -1;
  int needed = options.ransac_iterations;
  for (int it = 0; it < needed; ++it) {
    const Eigen::Vector3d& a = pts[pick(rng)];
    const Eigen::Vector3d& b = pts[pick(rng)];
    const Eigen::Vector3d& c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    const double d = n.dot(a);
    int count = 0;
    for (std::size_t i = 0; i < pts.size(); i += score_stride)
      count += std::abs(n.dot(pts[i]) - d) < options.ransac_threshold_mm;
    if (count > best_count) {
      best_count = count;
      best_n = n;
      best_d = d;
      const double w = static_cast<double>(count) / scored;
      const double miss = 1.0 - w * w * w;
      if (miss <= 0.0) {
        needed = std::min(needed, it + 1);
      } else if (miss < 1.0) {
        needed = std::min(needed, static_cast<int>(std::ceil(std::log(1e-6) / std::log(miss))));
      }
    }
  }
  if (best_count < 3) return fail("plane: no plane found in the board's depth samples");
  // Least squares on the inlier band, narrowed to 3 robust sigmas of the fit's own residuals.
  double band = options.ransac_threshold_mm;
  Eigen::Vector3d n = best_n;
  double d = best_d;
  std::vector<double> res;
  res.reserve(pts.size());
  std::size_t inliers = 0;
  double rms = 0.0;
  Eigen::Matrix3d w_covariance = Eigen::Matrix3d::Zero();
  constexpr int kBandPasses = 4;
  for (int it = 0; it < kBandPasses; ++it) {
    // The covariance of the last pass only: it is the one reported.
    inliers =
        fit_plane_in_band(pts, band, n, d, res, it == kBandPasses - 1 ? &w_covariance : nullptr);
    if (inliers == 0) return fail("plane: degenerate board samples");
    double ss = 0;
    for (double r : res) ss += r * r;
    rms = std::sqrt(ss / static_cast<double>(inliers));
    band = std::max(0.3, 3.0 * 1.4826 * median_abs(res));
  }
  BoardPlane plane;
  plane.normal = n;
  plane.offset_mm = d;
  plane.samples = static_cast<int>(pts.size());
  plane.inliers = static_cast<int>(inliers);
  plane.rms_mm = rms;
  plane.w_covariance = w_covariance;
  if (plane.inliers < static_cast<int>(0.3 * pts.size()))
    return fail("plane: under 30 % of the board's depth samples lie on one plane");
  return plane;
}

PointLookup intersect_ray(const CameraModel& camera, const BoardPlane& plane,
                          const Eigen::Vector2d& pixel, double center_sigma_px) {
  PointLookup out;
  const Eigen::Vector3d ray = camera.ray(pixel);
  const double denom = plane.normal.dot(ray);
  if (std::abs(denom) < 1e-6 * ray.norm()) {
    out.error = "the camera ray is parallel to the board plane";
    return out;
  }
  const double t = plane.offset_mm / denom;
  if (!(t > 0)) {
    out.error = "the board plane lies behind the camera";
    return out;
  }
  const Eigen::Vector3d p = t * ray;
  out.point = p;
  // Along the ray: the plane's error. Across it: the centre's pixel noise at this depth, as if
  // the pixel moved by σ on each image axis (fx and fy alike to within a pixel's aspect).
  const double lateral = center_sigma_px * p.z() * 2.0 / (camera.fx + camera.fy);
  const Eigen::Vector3d u = p.normalized();
  out.covariance = p.dot(plane.w_covariance * p) * p * p.transpose() +
                   lateral * lateral * (Eigen::Matrix3d::Identity() - u * u.transpose());
  return out;
}

double center_sigma_px(const BoardDetection& board, const CameraModel& camera, double floor_px) {
  const int n = static_cast<int>(board.circles.size());
  if (n <= 4) return floor_px;
  // The homography of the centres the lookup uses (perspective-corrected), in undistorted
  // normalized coordinates: not the detection's own, fitted to the raw ellipse centres, whose
  // lens distortion and offset from the true centres no homography has.
  std::vector<cv::Point2d> from, to;
  for (const DetectedCircle& c : board.circles) {
    const Eigen::Vector3d b = board.spec.circle_center(c.index);
    from.emplace_back(b.x(), b.y());
    const Eigen::Vector3d r = camera.ray(c.center_px);
    to.emplace_back(r.x(), r.y());
  }
  const cv::Mat h = cv::findHomography(from, to, 0);
  if (h.empty()) return floor_px;
  Eigen::Matrix3d hm;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) hm(r, c) = h.at<double>(r, c);
  double ss = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d q = hm * Eigen::Vector3d(from[k].x, from[k].y, 1.0);
    ss += (q.hnormalized() - Eigen::Vector2d(to[k].x, to[k].y)).squaredNorm();
  }
  ss *= 0.25 * (camera.fx + camera.fy) * (camera.fx + camera.fy);  // back to pixels
  return std::max(floor_px, std::sqrt(ss / (2.0 * n - 8.0)));
}

std::vector<PointLookup> lookup_points(const cv::Mat& cloud, const CameraModel& camera,
                                       const BoardDetection& board, LookupMethod method,
                                       const PlaneFitOptions& options) {
  std::vector<PointLookup> out;
  if (method == LookupMethod::interpolate) {
    for (const auto& c : board.circles) out.push_back(interpolate_point(cloud, c.center_px));
    return out;
  }
  std::string error;
  const std::optional<BoardPlane> plane = fit_board_plane(cloud, board, options, &error);
  const double sigma_px = center_sigma_px(board, camera, options.min_center_sigma_px);
  for (const auto& c : board.circles)
    out.push_back(plane ? intersect_ray(camera, *plane, c.center_px, sigma_px)
                        : PointLookup{{}, {}, error});
  return out;
}

}  // namespace handeye
