#pragma once
// Independent ground truth for the vision tests: the board rendered analytically (no OpenCV
// drawing, no code shared with the detector) by casting 4 x 4 rays per pixel through the camera
// model onto the board plane, then uneven illumination, blur and noise. The true centres are
// the camera projections of the board circles' centres.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/camera_model.hpp"

namespace synthetic {

struct Scene {
  handeye::BoardSpec spec;
  handeye::CameraModel camera;
  Eigen::Isometry3d board_to_camera = Eigen::Isometry3d::Identity();
  // Rendering of the printed spec; `printed` may differ from what the detector is told.
  double light = 210, dark = 35, background = 45;  // grey levels
  double gradient = 0.0;    // multiplicative illumination slope across the image width
  double vignetting = 0.0;  // 1 - vignetting · r² (r = 1 at the image corner)
  double blur_sigma = 0.0;
  double noise_sigma = 0.0;
  std::uint64_t seed = 1;
  int supersampling = 4;
};

// Board looking at the camera from `distance_mm` along the optical axis, its grid centre on the
// axis, rotated in-plane by `roll` and tilted by `tilt` about an axis in the board plane at
// angle `tilt_axis` (radians). The printed side faces the camera (board z away from it).
inline Eigen::Isometry3d board_pose(const handeye::BoardSpec& spec, double distance_mm, double roll,
                                    double tilt, double tilt_axis = 0.0,
                                    Eigen::Vector2d shift_mm = Eigen::Vector2d::Zero()) {
  const Eigen::Vector3d grid_centre((spec.cols - 1) * spec.spacing_mm / 2.0,
                                    (spec.rows - 1) * spec.spacing_mm / 2.0, 0.0);
  const Eigen::Vector3d axis(std::cos(tilt_axis), std::sin(tilt_axis), 0.0);
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(tilt, axis) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = Eigen::Vector3d(shift_mm.x(), shift_mm.y(), distance_mm) - r * grid_centre;
  return pose;
}

// 1 where the print is light, 0 where dark, -1 off the board (board frame mm).
inline int shade(const handeye::BoardSpec& s, double x, double y) {
  const Eigen::Vector2d lo = s.extent_min(), hi = s.extent_max();
  if (x < lo.x() || y < lo.y() || x > hi.x() || y > hi.y()) return -1;
  const int col = static_cast<int>(std::lround(x / s.spacing_mm));
  const int row = static_cast<int>(std::lround(y / s.spacing_mm));
  const int light = s.polarity == handeye::BoardPolarity::dark_on_light ? 1 : 0;
  if (col < 0 || row < 0 || col >= s.cols || row >= s.rows) return light;
  const int k = row * s.cols + col;
  const double dx = x - col * s.spacing_mm, dy = y - row * s.spacing_mm;
  const double d = s.circle_diameter(k);
  if (dx * dx + dy * dy > d * d / 4.0) return light;
  if (s.cross) {
    // The printed "×": two bars along the diagonals, 0.7 · d long (board_layout.cpp).
    const double a = (dx + dy) / std::sqrt(2.0), b = (dx - dy) / std::sqrt(2.0);
    const double hw = s.cross_line_width_mm / 2.0, hl = 0.35 * d;
    if ((std::abs(b) < hw && std::abs(a) < hl) || (std::abs(a) < hw && std::abs(b) < hl))
      return light;
  }
  return 1 - light;
}

// Board -> undistorted normalized image homography (z = 0 plane of the board).
inline Eigen::Matrix3d normalized_homography(const Eigen::Isometry3d& b2c) {
  Eigen::Matrix3d h;
  h.col(0) = b2c.linear().col(0);
  h.col(1) = b2c.linear().col(1);
  h.col(2) = b2c.translation();
  return h;
}

inline cv::Mat render(const Scene& sc) {
  const handeye::CameraModel& cam = sc.camera;
  const int n = sc.supersampling;
  const Eigen::Matrix3d to_board = normalized_homography(sc.board_to_camera).inverse();
  // Undistorted rays at a sub-pixel lattice, interpolated between lattice corners when distorted.
  cv::Mat img(cam.height, cam.width, CV_64FC1);
  auto ray_of = [&](double u, double v) -> Eigen::Vector2d {
    if (!cam.has_distortion()) return {(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy};
    const Eigen::Vector3d r = cam.ray({u, v});
    return {r.x(), r.y()};
  };
  std::vector<Eigen::Vector2d> corner((cam.width + 1) * (cam.height + 1));
  for (int v = 0; v <= cam.height; ++v)
    for (int u = 0; u <= cam.width; ++u) corner[v * (cam.width + 1) + u] = ray_of(u - 0.5, v - 0.5);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector2d& c00 = corner[v * (cam.width + 1) + u];
      const Eigen::Vector2d& c10 = corner[v * (cam.width + 1) + u + 1];
      const Eigen::Vector2d& c01 = corner[(v + 1) * (cam.width + 1) + u];
      const Eigen::Vector2d& c11 = corner[(v + 1) * (cam.width + 1) + u + 1];
      double sum = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double fu = (i + 0.5) / n, fv = (j + 0.5) / n;
          const Eigen::Vector2d r =
              (1 - fv) * ((1 - fu) * c00 + fu * c10) + fv * ((1 - fu) * c01 + fu * c11);
          const Eigen::Vector3d b = to_board * Eigen::Vector3d(r.x(), r.y(), 1.0);
          const int s = shade(sc.spec, b.x() / b.z(), b.y() / b.z());
          sum += s < 0 ? sc.background : (s ? sc.light : sc.dark);
        }
      const double x = (u - cam.width / 2.0) / (cam.width / 2.0);
      const double y = (v - cam.height / 2.0) / (cam.height / 2.0);
      const double illum = (1.0 + sc.gradient * x) * (1.0 - sc.vignetting * (x * x + y * y) / 2.0);
      img.at<double>(v, u) = sum / (n * n) * illum;
    }
  if (sc.blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), sc.blur_sigma);
  if (sc.noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_64FC1);
    cv::RNG rng(sc.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, sc.noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC1);  // rounds and saturates
  return out;
}

inline std::vector<Eigen::Vector2d> true_centers(const Scene& sc) {
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < sc.spec.circle_count(); ++k)
    out.push_back(*sc.camera.project(sc.board_to_camera * sc.spec.circle_center(k)));
  return out;
}

}  // namespace synthetic
