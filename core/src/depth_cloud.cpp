#include "handeye/core/depth_cloud.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace handeye {

cv::Mat ray_table(const CameraModel& camera) {
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument("camera: width and height must be positive");
  cv::Mat rays(camera.height, camera.width, CV_64FC2);
  for (int v = 0; v < camera.height; ++v) {
    auto* row = rays.ptr<cv::Vec2d>(v);
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d r = camera.ray(Eigen::Vector2d(u, v));
      row[u] = cv::Vec2d(r.x(), r.y());
    }
  }
  return rays;
}

cv::Mat organized_cloud_from_depth(const cv::Mat& depth, const cv::Mat& rays) {
  if (depth.type() != CV_16UC1)
    throw std::invalid_argument("depth: must be a 16-bit single-channel image (CV_16UC1), mm");
  if (rays.type() != CV_64FC2)
    throw std::invalid_argument("rays: must be a ray table from ray_table() (CV_64FC2)");
  if (depth.size() != rays.size())
    throw std::invalid_argument("depth: size " + std::to_string(depth.cols) + "x" +
                                std::to_string(depth.rows) + " differs from the camera's " +
                                std::to_string(rays.cols) + "x" + std::to_string(rays.rows));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat cloud(depth.size(), CV_32FC3);
  for (int v = 0; v < depth.rows; ++v) {
    const auto* d = depth.ptr<std::uint16_t>(v);
    const auto* r = rays.ptr<cv::Vec2d>(v);
    auto* out = cloud.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (d[u] == 0) {
        out[u] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      const double z = d[u];
      out[u] = cv::Vec3f(static_cast<float>(z * r[u][0]), static_cast<float>(z * r[u][1]),
                         static_cast<float>(z));
    }
  }
  return cloud;
}

cv::Mat organized_cloud_from_depth(const cv::Mat& depth, const CameraModel& camera) {
  if (depth.type() != CV_16UC1)
    throw std::invalid_argument("depth: must be a 16-bit single-channel image (CV_16UC1), mm");
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw std::invalid_argument("depth: size " + std::to_string(depth.cols) + "x" +
                                std::to_string(depth.rows) + " differs from the camera's " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height));
  return organized_cloud_from_depth(depth, ray_table(camera));
}

std::optional<Eigen::Vector3d> interpolate_cloud(const cv::Mat& cloud,
                                                 const Eigen::Vector2d& pixel) {
  if (cloud.type() != CV_32FC3 || !std::isfinite(pixel.x()) || !std::isfinite(pixel.y()))
    return std::nullopt;
  const int u0 = static_cast<int>(std::floor(pixel.x()));
  const int v0 = static_cast<int>(std::floor(pixel.y()));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= cloud.cols || v0 + 1 >= cloud.rows) return std::nullopt;
  const double fu = pixel.x() - u0, fv = pixel.y() - v0;
  // Each neighbour weighs by the area of the opposite sub-rectangle.
  const double w[4] = {(1 - fu) * (1 - fv), fu * (1 - fv), (1 - fu) * fv, fu * fv};
  const cv::Vec3f p[4] = {cloud.at<cv::Vec3f>(v0, u0), cloud.at<cv::Vec3f>(v0, u0 + 1),
                          cloud.at<cv::Vec3f>(v0 + 1, u0), cloud.at<cv::Vec3f>(v0 + 1, u0 + 1)};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(p[i][0]) || !std::isfinite(p[i][1]) || !std::isfinite(p[i][2]))
      return std::nullopt;
    sum += w[i] * Eigen::Vector3d(p[i][0], p[i][1], p[i][2]);
  }
  return sum;
}

}  // namespace handeye
