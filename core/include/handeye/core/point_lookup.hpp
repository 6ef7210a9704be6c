#pragma once
// Sub-pixel 2D -> 3D lookup of the ordered circle centres (end of section 3.2).
//
// interpolate: the paper's method (Cheng et al. 2021): the four pixels around the sub-pixel
//   centre weighted by the reciprocal of the sub-pixel area ratio, i.e. bilinear weights; an
//   invalid neighbour is dropped and the remaining weights renormalized.
// plane: a robust plane (RANSAC, then Gauss-Newton on the depth residuals of a 3-sigma inlier
//   band) through the valid cloud samples of the board region (the circle grid on the board,
//   grown but inside the board's edge; circle interiors excluded), intersected with the camera
//   ray through the centre: hundreds of samples average the TOF noise instead of four.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/camera_model.hpp"

namespace handeye {

enum class LookupMethod { interpolate, plane };
std::string_view to_string(LookupMethod method);  // "interpolate" | "plane"
std::optional<LookupMethod> parse_lookup_method(std::string_view text);

struct PointLookup {
  std::optional<Eigen::Vector3d> point;  // camera frame, mm
  // plane: the covariance of the point's error (camera frame, mm²), from the plane fit's own
  // residuals (along the ray) and the circle grid's residuals in the image (across it).
  std::optional<Eigen::Matrix3d> covariance;
  std::string error;  // why there is no point
};

// cloud: CV_32FC3 organized camera-frame points, NaN where invalid.
PointLookup interpolate_point(const cv::Mat& cloud, const Eigen::Vector2d& pixel);

struct BoardPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing away from the camera
  double offset_mm = 0.0;                             // normal · x = offset for x on the plane
  int samples = 0;                                    // valid cloud samples used
  int inliers = 0;
  double rms_mm = 0.0;  // of the inliers' distances
  // Covariance of w = normal / offset (the plane as w·x = 1, 1/mm²) from the Gauss-Newton
  // normal equations and the inliers' depth residuals: σ̂²·(JᵀJ)⁻¹.
  Eigen::Matrix3d w_covariance = Eigen::Matrix3d::Zero();
};

struct PlaneFitOptions {
  // Region: the circle grid's rectangle on the board grown by this many spacings, and at least
  // edge_margin_mm inside the board's edge.
  double dilation_spacing = 0.5;
  double edge_margin_mm = 5.0;
  bool exclude_circles = true;  // dark interiors are noisier on a TOF camera
  int max_samples = 3000;
  int ransac_iterations = 150;  // at most; fewer once the best inlier fraction makes a missed
                                // all-inlier sample less likely than 1e-6
  double ransac_threshold_mm = 10.0;
  // The circle centres' pixel noise is taken as at least this (px) in the point covariance: the
  // grid residuals of a clean synthetic image are near zero, and no real detector is exact.
  double min_center_sigma_px = 0.005;
};

std::optional<BoardPlane> fit_board_plane(const cv::Mat& cloud, const BoardDetection& board,
                                          const PlaneFitOptions& options, std::string* error);

// The camera ray through `pixel` (distortion removed) meets the plane. The covariance of the
// point p = r/(w·r) (r the ray): ∂p/∂w = −p·pᵀ puts the plane's error along the ray,
// (pᵀC_w p)·p·pᵀ; center_sigma_px (the centre's pixel noise) adds (σ·z/f)² across the ray.
PointLookup intersect_ray(const CameraModel& camera, const BoardPlane& plane,
                          const Eigen::Vector2d& pixel, double center_sigma_px = 0.0);

// The pixel noise of the detected circle centres: the RMS per axis of their residuals to a
// board-to-image homography fitted to them in undistorted coordinates (2n − 8 degrees of
// freedom), at least `floor_px`.
double center_sigma_px(const BoardDetection& board, const CameraModel& camera, double floor_px);

// One lookup per detected circle, index order. A plane that cannot be fitted gives every
// circle that error.
std::vector<PointLookup> lookup_points(const cv::Mat& cloud, const CameraModel& camera,
                                       const BoardDetection& board, LookupMethod method,
                                       const PlaneFitOptions& options = {});

}  // namespace handeye
