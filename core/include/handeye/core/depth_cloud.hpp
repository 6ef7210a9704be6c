#pragma once
// Depth image -> organized camera-frame cloud, for frames that come as a depth PNG (replay, the
// CLI) rather than from a driver that already delivers Frame::cloud, and the paper's
// 4-neighbour interpolation of that cloud at a sub-pixel circle centre (section 3.2).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "handeye/core/camera_model.hpp"

namespace handeye {

// Per-pixel undistorted ray directions (x/z, y/z) of `camera`, CV_64FC2 of height x width. Costly
// (one undistortion per pixel): build once per camera and reuse.
cv::Mat ray_table(const CameraModel& camera);

// `depth` CV_16UC1, z in mm along the optical axis, 0 = invalid -> CV_32FC3 of the same size,
// point = z · ray(u, v) in mm (distortion removed), NaN where the depth is 0. Throws
// std::invalid_argument when the type is wrong or the size differs from the camera's.
cv::Mat organized_cloud_from_depth(const cv::Mat& depth, const CameraModel& camera);
// The same name some callers use.
inline cv::Mat cloud_from_depth(const cv::Mat& depth, const CameraModel& camera) {
  return organized_cloud_from_depth(depth, camera);
}
// The same with a ray table from ray_table(camera) (no undistortion per call).
cv::Mat organized_cloud_from_depth(const cv::Mat& depth, const cv::Mat& rays);

// Bilinear (area-weighted, section 3.2) interpolation of an organized CV_32FC3 cloud at the
// sub-pixel `pixel` from its four neighbours. Empty when a neighbour is outside the image or
// invalid (NaN).
std::optional<Eigen::Vector3d> interpolate_cloud(const cv::Mat& cloud,
                                                 const Eigen::Vector2d& pixel);

}  // namespace handeye
