// The `plane` lookup's robust fit on a synthetic organized cloud with a known plane: recovered
// when most of the board region is off the plane (random depths, a second surface), and a clear
// error when under 30 % of the samples lie on one plane.
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "handeye/core/point_lookup.hpp"

namespace {

const Eigen::Vector3d kNormal = Eigen::Vector3d(0.2, -0.1, 1.0).normalized();
constexpr double kOffsetMm = 600.0;

// The default 4 x 5 board (50 mm spacing) seen face-on around the image centre, 60 px spacing.
handeye::BoardDetection board() {
  handeye::BoardDetection d;
  d.found = true;
  d.spacing_px = 60;
  d.board_to_image << 1.2, 0, 200, 0, 1.2, 150, 0, 0, 1;
  for (int k = 0; k < 20; ++k) {
    handeye::DetectedCircle c;
    c.index = k;
    c.center_px = {200.0 + 60 * (k % 5), 150.0 + 60 * (k / 5)};
    c.ellipse_center_px = c.center_px;
    c.diameter_px = c.major_px = c.minor_px = 25;
    d.circles.push_back(c);
  }
  return d;
}

// Every pixel on the plane normal·x = offset with `sigma` mm of noise along the ray, as on a TOF
// camera; a fraction `outliers` of them replaced by `outlier(rng)` (a depth along the same ray).
template <class Outlier>
cv::Mat cloud(const handeye::CameraModel& cam, double outliers, Outlier outlier,
              const Eigen::Vector3d& normal = kNormal, double offset = kOffsetMm,
              double sigma = 3.0, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  cv::Mat out(cam.height, cam.width, CV_32FC3);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray = cam.ray({u, v});
      double z = offset / normal.dot(ray) + noise(rng);
      if (unit(rng) < outliers) z = outlier(rng, z);
      const Eigen::Vector3d p = z * ray;
      out.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                          static_cast<float>(p.z()));
    }
  return out;
}

void require_true_plane(const handeye::BoardPlane& plane) {
  const double angle_deg = std::acos(std::min(1.0, plane.normal.dot(kNormal))) * 180.0 / M_PI;
  INFO("normal off by " << angle_deg << " deg, offset " << plane.offset_mm << " mm, inliers "
                        << plane.inliers << " of " << plane.samples);
  // ~1000 inliers with 3 mm noise spread ~90 mm (rms) about their centre: the normal's
  // standard error is ~3 / sqrt(1000) / 90 rad ~ 0.06 deg, which moves the offset by ~0.15 mm
  // (the samples' mean is ~130 mm off the normal through the camera); the bounds are ~5 sigma.
  CHECK(angle_deg < 0.3);
  CHECK(std::abs(plane.offset_mm - kOffsetMm) < 1.0);
  CHECK(plane.rms_mm < 4.0);
}

// The plane fitted to the default board's region of `c`; the test stops if there is none.
handeye::BoardPlane fitted(const cv::Mat& c) {
  std::string error;
  const auto plane = handeye::fit_board_plane(c, board(), {}, &error);
  INFO(error);
  REQUIRE(plane);
  return *plane;
}

}  // namespace

TEST_CASE("plane fit: 55 % of the samples at random depths", "[vision][3d][plane]") {
  const handeye::CameraModel cam;
  std::uniform_real_distribution<double> depth(300.0, 900.0);
  const cv::Mat c = cloud(cam, 0.55, [&](std::mt19937& rng, double) { return depth(rng); });
  const handeye::BoardPlane plane = fitted(c);
  require_true_plane(plane);
  CHECK(plane.inliers < 0.5 * plane.samples);
  // The points: the camera ray through each centre meets the true plane there.
  const auto pts = handeye::lookup_points(c, cam, board(), handeye::LookupMethod::plane);
  for (const auto& circle : board().circles) {
    const Eigen::Vector3d ray = cam.ray(circle.center_px);
    const Eigen::Vector3d truth = kOffsetMm / kNormal.dot(ray) * ray;
    REQUIRE(pts[circle.index].point);
    CHECK((*pts[circle.index].point - truth).norm() < 1.0);
  }
}

TEST_CASE("plane fit: 40 % of the samples on a second surface 60 mm nearer",
          "[vision][3d][plane]") {
  const handeye::CameraModel cam;
  const cv::Mat c = cloud(cam, 0.4, [](std::mt19937&, double z) { return z - 60.0; });
  require_true_plane(fitted(c));
}

TEST_CASE("plane fit: noise along the rays does not tilt the plane", "[vision][3d][plane]") {
  // A board tilted 30 degrees with 10 mm of range noise: an orthogonal (total least squares) fit
  // takes the ray noise for isotropic and tilts the plane by about σ²·sin(2·tilt)/(2·s²) (s² the
  // samples' variance along the tilt, ~(270 mm)²/12 here): ~0.4 deg. The mean over 16 frames
  // has a standard error of ~0.04 deg, so the bound below separates the two by many sigmas.
  const handeye::CameraModel cam;
  const double tilt = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d normal(0.0, std::sin(tilt), std::cos(tilt));
  Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
  double mean_offset_error = 0.0;
  constexpr int kFrames = 16;
  for (unsigned seed = 1; seed <= kFrames; ++seed) {
    const cv::Mat c = cloud(
        cam, 0.0, [](std::mt19937&, double z) { return z; }, normal, kOffsetMm, 10.0, seed);
    const handeye::BoardPlane plane = fitted(c);
    mean_normal += plane.normal / kFrames;
    mean_offset_error += (plane.offset_mm - kOffsetMm) / kFrames;
  }
  const double angle_deg =
      std::acos(std::min(1.0, mean_normal.normalized().dot(normal))) * 180.0 / M_PI;
  INFO("mean normal off by " << angle_deg << " deg, mean offset error " << mean_offset_error
                             << " mm");
  CHECK(angle_deg < 0.12);
  CHECK(std::abs(mean_offset_error) < 0.5);
}

TEST_CASE("plane lookup: the stated covariance matches the points' scatter",
          "[vision][3d][plane]") {
  // 40 frames of a tilted board with 6 mm of range noise: each point's error against the truth,
  // in the metric of the covariance the lookup stated for it. Along the ray the error is the
  // plane's; across it there is none here (exact centres), so d² = eᵀΣ⁻¹e follows χ²₁: mean 1.
  // The circles of a frame share one plane (3 parameters), so the 800 values carry about 120
  // degrees of freedom: the mean is known to about ±0.13.
  const handeye::CameraModel cam;
  const double tilt = 25.0 * M_PI / 180.0;
  const Eigen::Vector3d normal(std::sin(tilt), 0.0, std::cos(tilt));
  double d2_sum = 0.0;
  int n = 0;
  constexpr int kFrames = 40;
  for (unsigned seed = 1; seed <= kFrames; ++seed) {
    const cv::Mat c = cloud(
        cam, 0.0, [](std::mt19937&, double z) { return z; }, normal, kOffsetMm, 6.0, seed);
    const auto pts = handeye::lookup_points(c, cam, board(), handeye::LookupMethod::plane);
    for (const auto& circle : board().circles) {
      const auto& q = pts[static_cast<std::size_t>(circle.index)];
      REQUIRE(q.point);
      REQUIRE(q.covariance);
      const Eigen::Vector3d ray = cam.ray(circle.center_px);
      const Eigen::Vector3d e = *q.point - kOffsetMm / normal.dot(ray) * ray;
      d2_sum += e.dot(q.covariance->ldlt().solve(e));
      ++n;
    }
  }
  const double mean_d2 = d2_sum / n;
  INFO("mean d² " << mean_d2);
  CHECK(mean_d2 > 0.6);
  CHECK(mean_d2 < 1.5);
}

TEST_CASE("plane fit: under 30 % on one plane is an error", "[vision][3d][plane]") {
  const handeye::CameraModel cam;
  std::uniform_real_distribution<double> depth(300.0, 900.0);
  const cv::Mat c = cloud(cam, 0.8, [&](std::mt19937& rng, double) { return depth(rng); });
  std::string error;
  const auto plane = handeye::fit_board_plane(c, board(), {}, &error);
  CHECK_FALSE(plane);
  INFO(error);
  CHECK(error.find("under 30 %") != std::string::npos);
}
