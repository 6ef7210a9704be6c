#include "handeye/core/point_lookup.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <random>

namespace handeye {
namespace {

bool valid(const cv::Vec3f& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && p[2] > 0;
}

// Least-squares plane through points (smallest principal axis), normal pointing away from the
// camera (+z side).
bool fit_plane(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& n, double& d) {
  if (pts.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  n = es.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  d = n.dot(mean);
  return std::isfinite(d);
}

double median_abs(std::vector<double> v) {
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
  // Board region: convex hull of the centres, grown toward the board edge.
  std::vector<cv::Point> centers, hull;
  for (const auto& c : board.circles)
    centers.emplace_back(static_cast<int>(std::lround(c.center_px.x())),
                         static_cast<int>(std::lround(c.center_px.y())));
  cv::convexHull(centers, hull);
  cv::Mat mask = cv::Mat::zeros(cloud.size(), CV_8UC1);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  const int grow = std::max(1, static_cast<int>(options.dilation_spacing * board.spacing_px));
  cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, {2 * grow + 1, 2 * grow + 1}));
  if (options.exclude_circles)
    for (const auto& c : board.circles)
      cv::ellipse(mask,
                  cv::RotatedRect(cv::Point2f(static_cast<float>(c.ellipse_center_px.x()),
                                              static_cast<float>(c.ellipse_center_px.y())),
                                  cv::Size2f(static_cast<float>(c.major_px * 1.2 + 2),
                                             static_cast<float>(c.minor_px * 1.2 + 2)),
                                  static_cast<float>(c.angle_rad * 180.0 / M_PI)),
                  cv::Scalar(0), cv::FILLED);
  const int area = cv::countNonZero(mask);
  const int stride =
      std::max(1, static_cast<int>(std::ceil(std::sqrt(area / double(options.max_samples)))));
  std::vector<Eigen::Vector3d> pts;
  for (int v = 0; v < mask.rows; v += stride) {
    const uchar* m = mask.ptr<uchar>(v);
    const cv::Vec3f* p = cloud.ptr<cv::Vec3f>(v);
    for (int u = (v / stride) % stride; u < mask.cols; u += stride)
      if (m[u] && valid(p[u])) pts.emplace_back(p[u][0], p[u][1], p[u][2]);
  }
  if (pts.size() < 30) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "plane: only %zu valid depth samples on the board region (need 30)", pts.size());
    return fail(buf);
  }
  // RANSAC with a fixed seed: the same frame gives the same plane.
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0;
  int best_count = -1;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    const Eigen::Vector3d& a = pts[pick(rng)];
    const Eigen::Vector3d& b = pts[pick(rng)];
    const Eigen::Vector3d& c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-6) continue;
    n.normalize();
    const double d = n.dot(a);
    int count = 0;
    for (const auto& p : pts) count += std::abs(n.dot(p) - d) < options.ransac_threshold_mm;
    if (count > best_count) {
      best_count = count;
      best_n = n;
      best_d = d;
    }
  }
  if (best_count < 3) return fail("plane: no plane found in the board's depth samples");
  // Least squares on the inlier band, narrowed to 3 robust sigmas of the fit's own residuals.
  double band = options.ransac_threshold_mm;
  Eigen::Vector3d n = best_n;
  double d = best_d;
  std::vector<Eigen::Vector3d> in;
  for (int it = 0; it < 4; ++it) {
    in.clear();
    for (const auto& p : pts)
      if (std::abs(n.dot(p) - d) < band) in.push_back(p);
    if (!fit_plane(in, n, d)) return fail("plane: degenerate board samples");
    std::vector<double> res;
    for (const auto& p : in) res.push_back(std::abs(n.dot(p) - d));
    band = std::max(0.3, 3.0 * 1.4826 * median_abs(res));
  }
  BoardPlane plane;
  plane.normal = n;
  plane.offset_mm = d;
  plane.samples = static_cast<int>(pts.size());
  plane.inliers = static_cast<int>(in.size());
  double ss = 0;
  for (const auto& p : in) ss += std::pow(n.dot(p) - d, 2);
  plane.rms_mm = std::sqrt(ss / std::max<std::size_t>(1, in.size()));
  if (plane.inliers < static_cast<int>(0.3 * pts.size()))
    return fail("plane: under 30 % of the board's depth samples lie on one plane");
  return plane;
}

PointLookup intersect_ray(const CameraModel& camera, const BoardPlane& plane,
                          const Eigen::Vector2d& pixel) {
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
  out.point = t * ray;
  return out;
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
  for (const auto& c : board.circles)
    out.push_back(plane ? intersect_ray(camera, *plane, c.center_px) : PointLookup{{}, error});
  return out;
}

}  // namespace handeye
