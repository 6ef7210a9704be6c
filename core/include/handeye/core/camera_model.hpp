#pragma once
// Pinhole camera with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3). Pixel (u, v):
// u right, v down, the centre of the top-left pixel at (0, 0). Camera frame: x right, y down,
// z forward along the optical axis. Lengths in millimetres.
#include <Eigen/Dense>
#include <optional>

namespace handeye {

struct CameraModel {
  int width = 640;
  int height = 480;
  double fx = 570.0, fy = 570.0, cx = 319.5, cy = 239.5;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;

  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }

  // Distortion applied to normalized image coordinates (x/z, y/z).
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  // Inverse of distort, by fixed-point iteration (converges for realistic lenses).
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const;

  // Camera-frame point -> pixel; empty when the point is not in front of the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point_camera) const;
  // Pixel -> unit-z ray direction (x, y, 1) in the camera frame, distortion removed.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;
  bool contains(const Eigen::Vector2d& pixel) const;
};

}  // namespace handeye
