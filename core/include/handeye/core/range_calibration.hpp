#pragma once
// TOF range calibration (Lindner & Kolb 2006; Fuchs & Hirzinger 2008): the systematic range error
// of a TOF camera (wiggling along the range, a bias that grows as the return gets darker) is the
// same in every frame, so no estimator averages it out; it is measured once per camera from board
// captures and subtracted from every frame before the board lookup and peach localization.
//
// Reference: each capture's board pose from cv::solvePnP of the detected, ordered circle centres
// (intensity image only, independent of the depth), hence the true range along every board
// pixel's ray. Residual = measured range − true range, sampled on the light print and inside the
// dark circles (both reflectances are needed to separate the terms), away from print edges and
// the board border (mixed pixels) and invalid depth.
//
// Model, linear in its parameters and generic (nothing of a particular camera's formula):
//   e(r, a) = s(r) + g(a)
//   s: uniform cubic B-spline in the range r (mm), knots every ~60 mm over the sampled span;
//   g: piecewise linear in the range-normalised amplitude a = intensity · (r / r_ref)^p (p: the
//      camera's amplitude falloff exponent; 2 for an uncompensated inverse-square return), with
//      g = 0 at its top knot (the gauge: a constant belongs to s).
// Fitted by weighted least squares (weights from each amplitude bin's robust σ, outliers beyond
// a few σ dropped) with a light second-difference penalty, which also bridges knots without
// data (the gap between dark and light print) by straight lines. Outside the fitted spans the
// model is clamped to its end values, never extrapolated; apply() counts those pixels.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/board_detection.hpp"
#include "handeye/core/frame.hpp"

namespace handeye {

// How many pixels one apply() corrected, and how many of them lay outside the fitted spans.
struct RangeCorrectionStats {
  int corrected = 0;              // valid depth pixels
  int range_clamped = 0;          // range outside the fitted span: end value used
  int amplitude_clamped = 0;      // amplitude outside the fitted span: end value used
  int saturated = 0;              // intensity at 255: the amplitude is only a lower bound
  double mean_correction_mm = 0;  // mean of what was subtracted from the range
};

class RangeCalibration {
 public:
  // No correction (apply() leaves frames unchanged).
  RangeCalibration() = default;
  // range_coefficients: the cubic B-spline's control values (segments + 3) over
  // [range_min_mm, range_max_mm]; amplitude_values: g at amplitude_knots equally spaced
  // knots over [amplitude_min, amplitude_max] (the last one is the gauge, 0). Throws
  // std::invalid_argument naming the field when the spans or sizes are inconsistent.
  RangeCalibration(double range_min_mm, double range_max_mm, std::vector<double> range_coefficients,
                   double amplitude_min, double amplitude_max, std::vector<double> amplitude_values,
                   double amplitude_reference_mm, double amplitude_falloff_exponent);

  bool empty() const { return range_coefficients_.empty(); }

  // The modelled range error (mm, + = the camera reads farther), clamped to the fitted spans.
  double error_mm(double range_mm, double amplitude) const;
  double range_term_mm(double range_mm) const;       // s(r)
  double amplitude_term_mm(double amplitude) const;  // g(a)
  double normalized_amplitude(double intensity, double range_mm) const;

  // Subtracts e(r, a) from every valid depth pixel's range, with r and a at the corrected range
  // (the fixed point of r = measured − e(r, a(r)): the model is fitted against true ranges),
  // and rebuilds the organized cloud from the corrected (unrounded) z: the depth image stays
  // whole millimetres, but a correction re-rounded onto integer depths would lose its
  // sub-millimetre part on every pixel alike. Needs intensity (CV_8UC1) and depth (CV_16UC1) of the
  // camera's size; throws std::invalid_argument naming the field otherwise. `rays` from
  // ray_table(frame.camera) (the overload without it builds one: costly, once per camera is
  // enough).
  RangeCorrectionStats apply(Frame& frame) const;
  RangeCorrectionStats apply(Frame& frame, const cv::Mat& rays) const;

  double range_min_mm() const { return range_min_; }
  double range_max_mm() const { return range_max_; }
  double amplitude_min() const { return amplitude_min_; }
  double amplitude_max() const { return amplitude_max_; }
  double amplitude_reference_mm() const { return amplitude_reference_; }
  double amplitude_falloff_exponent() const { return falloff_; }
  const std::vector<double>& range_coefficients() const { return range_coefficients_; }
  const std::vector<double>& amplitude_values() const { return amplitude_values_; }
  // Positions of the range knots (segment ends) and of the amplitude knots.
  std::vector<double> range_knots_mm() const;
  std::vector<double> amplitude_knots() const;

 private:
  void build_tables();

  double range_min_ = 0, range_max_ = 0, amplitude_min_ = 0, amplitude_max_ = 0;
  double amplitude_reference_ = 500.0, falloff_ = 2.0;
  std::vector<double> range_coefficients_, amplitude_values_;
  // Lookup tables for apply(): s and (r / r_ref)^p every kTableStep mm over the range span, g
  // every kTableStep amplitude units over its span.
  std::vector<float> range_table_, falloff_table_, amplitude_table_;
};

// One residual of the fit: where (reference range, normalised amplitude) and how much.
struct RangeSample {
  double range_mm = 0;     // true range along the pixel's ray (from the board pose)
  double amplitude = 0;    // normalised with the true range
  double residual_mm = 0;  // measured − true range
  bool dark = false;       // inside a circle (for the report)
  int capture = 0;
};

struct RangeCalibrationOptions {
  double range_knot_spacing_mm = 60.0;
  int amplitude_knots = 12;
  double amplitude_reference_mm = 500.0;
  double amplitude_falloff_exponent = 2.0;  // set from the camera (the simulator's default: 1)
  int samples_per_capture = 6000;           // light and dark together, strided evenly
  double edge_margin_px = 2.0;              // from print edges (mixed reflectance)
  double border_margin_px = 3.0;            // from the board's outline (flying pixels)
  double outlier_sigmas = 4.0;
  double smoothness = 0.01;  // second-difference penalty, relative to the data's weight per knot
  double ridge = 1e-6;       // relative, keeps the normal equations definite
  int min_captures = 2;
  int min_samples = 500;
};

// The board's pose in the camera frame from cv::solvePnP of the detected, ordered centres.
// Throws std::invalid_argument when the detection is not usable.
Eigen::Isometry3d board_pose_from_detection(const BoardDetection& detection, const BoardSpec& spec,
                                            const CameraModel& camera);

// The residual samples of one capture given the board's pose (board frame -> camera frame).
// Reads the measured range from frame.cloud when present (unrounded), else from depth.
std::vector<RangeSample> collect_range_samples(const Frame& frame,
                                               const Eigen::Isometry3d& board_to_camera,
                                               const BoardSpec& spec,
                                               const RangeCalibrationOptions& options = {},
                                               int capture = 0);

struct RangeCalibrationFit {
  RangeCalibration calibration;
  int captures_used = 0;
  std::vector<int> samples_per_capture;
  int samples = 0, light_samples = 0, dark_samples = 0, outliers = 0;
  double rms_before_mm = 0, rms_after_mm = 0;  // every kept residual, noise included
  // RMS of the mean residual per (25 mm range x amplitude knot) cell, weighted by its samples:
  // the systematic part; each cell mean still holds its noise σ/sqrt(n).
  double binned_rms_before_mm = 0, binned_rms_after_mm = 0;
  std::vector<std::string> warnings;  // captures skipped, and why
  std::string report() const;         // readable, several lines
};

// A capture for the fit: the frame and its board detection (found, ordered).
struct RangeCalibrationCapture {
  const Frame* frame = nullptr;
  const BoardDetection* detection = nullptr;
};

// Throws std::invalid_argument naming the reason: fewer than min_captures usable captures,
// fewer than min_samples valid samples, a null frame or detection.
RangeCalibrationFit fit_range_calibration(const std::vector<RangeCalibrationCapture>& captures,
                                          const BoardSpec& spec,
                                          const RangeCalibrationOptions& options = {});

// The model fit alone, on given samples (spans from the samples). Throws std::invalid_argument
// when there are fewer than min_samples or the options are invalid.
RangeCalibrationFit fit_range_model(const std::vector<RangeSample>& samples,
                                    const RangeCalibrationOptions& options = {});

}  // namespace handeye
