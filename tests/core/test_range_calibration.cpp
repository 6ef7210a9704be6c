// The TOF range calibration model (range_calibration.hpp) on its own synthetic residuals: known
// parameters recovered, apply() against the closed form, and bad input rejected with the reason.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "handeye/core/range_calibration.hpp"

using namespace handeye;

namespace {

// A known model: 10 spline segments over 400-1000 mm (60 mm), 8 amplitude knots over 20-220.
RangeCalibration known_model() {
  std::vector<double> s = {1.5, 0.2, -1.4, -2.0, -0.9, 0.7, 1.9, 1.6, 0.1, -1.2, -1.9, -0.8, 0.6};
  std::vector<double> g = {5.5, 4.6, 3.8, 2.9, 2.1, 1.2, 0.4, 0.0};
  return RangeCalibration(400, 1000, s, 20, 220, g, 500, 1.0);
}

// Samples of the model on a range x amplitude grid that includes the span ends (so the fit
// picks the same knots), Gaussian noise, and `outlier_share` gross errors of ±(50..150) mm.
std::vector<RangeSample> synthetic_samples(const RangeCalibration& m, double sigma,
                                           double outlier_share, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<RangeSample> out;
  for (int i = 0; i <= 120; ++i)
    for (int k = 0; k <= 200; k += 2) {
      RangeSample s;
      s.range_mm = 400 + 5.0 * i;
      s.amplitude = 20 + k;
      s.residual_mm = m.error_mm(s.range_mm, s.amplitude) + noise(rng);
      if (uni(rng) < outlier_share)
        s.residual_mm += (uni(rng) < 0.5 ? -1 : 1) * (50 + 100 * uni(rng));
      s.dark = s.amplitude < 60;
      out.push_back(s);
    }
  return out;
}

}  // namespace

TEST_CASE("range calibration: a fit on the model's own residuals recovers its parameters",
          "[core][range]") {
  const RangeCalibration truth = known_model();
  RangeCalibrationOptions o;
  o.range_knot_spacing_mm = 60.0;
  o.amplitude_knots = 8;
  o.amplitude_falloff_exponent = 1.0;
  o.smoothness = 0.0;  // unpenalized: the estimate is unbiased
  for (const double outliers : {0.0, 0.02}) {
    const std::vector<RangeSample> samples = synthetic_samples(truth, 1.0, outliers, 5);
    const RangeCalibrationFit fit = fit_range_model(samples, o);
    INFO(fit.report());
    const RangeCalibration& c = fit.calibration;
    REQUIRE(c.range_coefficients().size() == truth.range_coefficients().size());
    REQUIRE(c.amplitude_values().size() == truth.amplitude_values().size());
    CHECK(c.range_min_mm() == Approx(400));
    CHECK(c.range_max_mm() == Approx(1000));
    CHECK(c.amplitude_min() == Approx(20));
    CHECK(c.amplitude_max() == Approx(220));
    // 12221 samples of σ = 1 mm over 20 parameters: the function values have standard errors
    // of a few hundredths of a millimetre. The spline's end control values themselves are
    // loose (at a span end only a sixth of the end value enters the curve) and are compared
    // through the curve.
    for (double r = 400; r <= 1000; r += 10)
      CHECK(c.range_term_mm(r) == Approx(truth.range_term_mm(r)).margin(0.15));
    for (std::size_t i = 0; i < c.amplitude_values().size(); ++i)
      CHECK(c.amplitude_values()[i] == Approx(truth.amplitude_values()[i]).margin(0.15));
    CHECK(fit.rms_after_mm == Approx(1.0).margin(0.05));  // only the noise is left
    if (outliers > 0) CHECK(fit.outliers > 0.8 * outliers * samples.size());
  }
}

TEST_CASE(
    "range calibration: apply subtracts the model read at the corrected range along each ray, "
    "clamped outside the span",
    "[core][range]") {
  const RangeCalibration m = known_model();
  CameraModel cam;
  cam.width = 64, cam.height = 48, cam.fx = cam.fy = 60, cam.cx = 31.5, cam.cy = 23.5;
  Frame f;
  f.camera = cam;
  f.intensity = cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(100));
  f.depth = cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(700));
  f.depth.at<std::uint16_t>(0, 0) = 0;     // invalid stays invalid
  f.depth.at<std::uint16_t>(1, 1) = 1500;  // beyond the range span: clamped
  const RangeCorrectionStats st = m.apply(f);
  CHECK(st.corrected == cam.width * cam.height - 1);
  CHECK(st.range_clamped == 1);
  CHECK(f.depth.at<std::uint16_t>(0, 0) == 0);
  CHECK(std::isnan(f.cloud.at<cv::Vec3f>(0, 0)[2]));
  for (const auto& [u, v, z] : {std::tuple{10, 20, 700.0}, {40, 5, 700.0}, {1, 1, 1500.0}}) {
    const Eigen::Vector3d ray = cam.ray(Eigen::Vector2d(u, v));
    const double range = z * ray.norm();
    // The model is a function of the true range and of the amplitude normalized with it
    // (falloff exponent 1, reference 500 mm): the corrected range r solves
    // r = range − e(r, 100·r / 500), here to convergence.
    double r = range;
    for (int i = 0; i < 100; ++i) r = range - m.error_mm(r, 100 * r / 500);
    CHECK(r + m.error_mm(r, 100 * r / 500) == Approx(range).margin(1e-9));
    const double expected = r / ray.norm();
    INFO("pixel " << u << ", " << v);
    CHECK(f.cloud.at<cv::Vec3f>(v, u)[2] == Approx(expected).margin(0.02));  // table lookup
    CHECK(f.depth.at<std::uint16_t>(v, u) == std::lround(expected));
  }
  // Clamped: the end value, not an extrapolation.
  CHECK(m.range_term_mm(1500) == Approx(m.range_term_mm(1000)));
  CHECK(m.amplitude_term_mm(400) == Approx(0.0));
  CHECK(m.amplitude_term_mm(0) == Approx(5.5));
}

TEST_CASE("range calibration: bad input is a clear error naming the reason", "[core][range]") {
  const BoardSpec spec;
  RangeCalibrationOptions o;
  // A detection that was "found" at a valid board pose, on frames without any valid depth.
  CameraModel cam;
  Eigen::Isometry3d board_to_camera = Eigen::Isometry3d::Identity();
  board_to_camera.translation() = Eigen::Vector3d(-100, -75, 700);
  BoardDetection det;
  det.found = true;
  for (int k = 0; k < spec.circle_count(); ++k) {
    DetectedCircle c;
    c.index = k;
    c.center_px = c.ellipse_center_px = *cam.project(board_to_camera * spec.circle_center(k));
    det.circles.push_back(c);
  }
  Frame empty_depth;
  empty_depth.camera = cam;
  empty_depth.intensity = cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(150));
  empty_depth.depth = cv::Mat::zeros(cam.height, cam.width, CV_16UC1);

  // The pose from the synthetic detection is the one it was made from.
  const Eigen::Isometry3d pose = board_pose_from_detection(det, spec, cam);
  CHECK((pose.translation() - board_to_camera.translation()).norm() < 1e-3);

  CHECK_THROWS_WITH(fit_range_calibration({{&empty_depth, &det}}, spec, o),
                    Catch::Contains("captures: 0 usable") && Catch::Contains("need at least 2") &&
                        Catch::Contains("no valid depth on the board"));
  CHECK_THROWS_WITH(fit_range_calibration({}, spec, o), Catch::Contains("need at least 2"));
  BoardDetection not_found;
  not_found.error = "3 circles found";
  CHECK_THROWS_WITH(
      fit_range_calibration({{&empty_depth, &not_found}, {&empty_depth, &not_found}}, spec, o),
      Catch::Contains("board not detected (3 circles found)"));
  CHECK_THROWS_WITH(fit_range_calibration({{nullptr, &det}}, spec, o),
                    Catch::Contains("captures[0]: frame or detection missing"));
  CHECK_THROWS_WITH(fit_range_model({}, o), Catch::Contains("samples: 0 valid board samples"));
  RangeCalibrationOptions bad = o;
  bad.range_knot_spacing_mm = 0;
  CHECK_THROWS_WITH(fit_range_model({}, bad),
                    Catch::Contains("options.range_knot_spacing_mm: must be positive"));
  CHECK_THROWS_WITH(RangeCalibration(900, 400, {0, 0, 0, 0}, 0, 1, {0, 0}, 500, 1),
                    Catch::Contains("range_min_mm < range_max_mm"));
  CHECK_THROWS_WITH(RangeCalibration(400, 900, {0, 0}, 0, 1, {0, 0}, 500, 1),
                    Catch::Contains("range_coefficients needs at least 4"));
  Frame wrong = empty_depth;
  wrong.intensity = cv::Mat::zeros(cam.height, cam.width, CV_16UC1);
  CHECK_THROWS_WITH(known_model().apply(wrong), Catch::Contains("frame.intensity"));
}
