#pragma once
// A small, independent renderer of peach scenes for the localization tests: spheres (peaches)
// with Lambert shading, flat elliptic leaves as occluders, a dull background plane, ray traced
// per pixel into an organized cloud, a depth image and a registered colour image, with Gaussian
// depth noise along each ray and colour noise. Ground truth is the sphere centres themselves.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "handeye/core/frame.hpp"

namespace handeye::test {

struct ScenePeach {
  Eigen::Vector3d center;  // camera frame, mm
  double radius = 35.0;
  cv::Vec3b bgr{40, 80, 215};  // red-orange skin
};

// A leaf: a flat ellipse facing the camera (normal = -z, tilted by `tilt` about x).
struct SceneLeaf {
  Eigen::Vector3d center;
  double half_length = 40.0, half_width = 15.0;  // mm, along its rotated x and y
  double angle = 0.0;                            // in-plane rotation, radians
  cv::Vec3b bgr{50, 140, 45};
};

struct PeachScene {
  CameraModel camera;
  std::vector<ScenePeach> peaches;
  std::vector<SceneLeaf> leaves;
  double background_z = 1600.0;  // mm, a wall of dull brown-grey
  cv::Vec3b background_bgr{95, 105, 115};
  // Depth noise along the ray, the simulated TOF camera's default magnitude (drivers/
  // tof_noise.hpp, without its amplitude terms): sigma = sigma_a + sigma_b · d², d in metres.
  double sigma_a_mm = 1.2;
  double sigma_b_mm_per_m2 = 2.8;
  double color_sigma = 4.0;
  unsigned seed = 1;
};

inline Frame render(const PeachScene& scene) {
  const CameraModel& cam = scene.camera;
  Frame frame;
  frame.camera = cam;
  frame.color.create(cam.height, cam.width, CV_8UC3);
  frame.depth.create(cam.height, cam.width, CV_16UC1);
  frame.cloud.create(cam.height, cam.width, CV_32FC3);
  frame.intensity.create(cam.height, cam.width, CV_8UC1);
  std::mt19937 rng(scene.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray = cam.ray(Eigen::Vector2d(u, v));  // unit z
      const Eigen::Vector3d dir = ray.normalized();
      double best_t = nan;  // distance along the unit direction
      Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();
      cv::Vec3b base = scene.background_bgr;
      auto take = [&](double t, const Eigen::Vector3d& n, const cv::Vec3b& c) {
        if (t > 0 && (std::isnan(best_t) || t < best_t)) {
          best_t = t;
          normal = n;
          base = c;
        }
      };
      take(scene.background_z / dir.z(), -Eigen::Vector3d::UnitZ(), scene.background_bgr);
      for (const ScenePeach& p : scene.peaches) {
        const double b = dir.dot(p.center);
        const double disc = b * b - (p.center.squaredNorm() - p.radius * p.radius);
        if (disc < 0) continue;
        const double t = b - std::sqrt(disc);
        take(t, (t * dir - p.center).normalized(), p.bgr);
      }
      for (const SceneLeaf& l : scene.leaves) {
        const double t = l.center.z() / dir.z();
        const Eigen::Vector3d hit = t * dir - l.center;
        const double x = std::cos(l.angle) * hit.x() + std::sin(l.angle) * hit.y();
        const double y = -std::sin(l.angle) * hit.x() + std::cos(l.angle) * hit.y();
        if ((x * x) / (l.half_length * l.half_length) + (y * y) / (l.half_width * l.half_width) <=
            1.0)
          take(t, -Eigen::Vector3d::UnitZ(), l.bgr);
      }
      // Light at the camera: Lambert with an ambient floor.
      const double shade = 0.35 + 0.65 * std::max(0.0, -normal.dot(dir));
      cv::Vec3b& c = frame.color.at<cv::Vec3b>(v, u);
      for (int k = 0; k < 3; ++k)
        c[k] = cv::saturate_cast<std::uint8_t>(base[k] * shade + scene.color_sigma * unit(rng));
      const double d_m = best_t / 1000.0;
      const double sigma = scene.sigma_a_mm + scene.sigma_b_mm_per_m2 * d_m * d_m;
      const double t_noisy = best_t + sigma * unit(rng);
      const Eigen::Vector3d p = t_noisy * dir;
      frame.cloud.at<cv::Vec3f>(v, u) = cv::Vec3f(
          static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      frame.depth.at<std::uint16_t>(v, u) = cv::saturate_cast<std::uint16_t>(std::lround(p.z()));
      frame.intensity.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(255 * shade);
    }
  return frame;
}

}  // namespace handeye::test
