// The TOF error model, measured on rendered walls against its own definition (tof_noise.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "handeye/drivers/simulation.hpp"
#include "handeye/drivers/tof_renderer.hpp"

using namespace handeye;
using namespace handeye::drivers;

namespace {

struct WallStats {
  double mean = 0, variance = 0, predicted_variance = 0, predicted_mean = 0;
  int valid = 0, total = 0;
};

// A fronto-parallel wall at z = `distance`; statistics of (depth - z) over the central part of
// the image against the model's prediction per pixel.
WallStats wall_stats(const TofNoise& noise, double distance, double reflectance, int frames = 2) {
  TofRendererOptions o;
  o.camera = default_tof_camera_model();
  o.noise = noise;
  SimScene scene;
  BackgroundPlane wall;
  wall.normal = {0, 0, 1};
  wall.offset_mm = distance;
  wall.reflectance = reflectance;
  scene.planes.push_back(wall);
  const TofRenderer renderer(o, scene);
  const cv::Mat rays = [&] {
    cv::Mat r(o.camera.height, o.camera.width, CV_64FC1);
    for (int v = 0; v < o.camera.height; ++v)
      for (int u = 0; u < o.camera.width; ++u)
        r.at<double>(v, u) = o.camera.ray(Eigen::Vector2d(u, v)).norm();
    return r;
  }();
  WallStats s;
  double sum = 0, sum2 = 0, pred_var = 0, pred_mean = 0;
  for (int f = 0; f < frames; ++f) {
    const Frame frame = renderer.render(Eigen::Isometry3d::Identity(), f);
    for (int v = 120; v < 360; ++v)
      for (int u = 160; u < 480; ++u) {
        ++s.total;
        const std::uint16_t d = frame.depth.at<std::uint16_t>(v, u);
        if (d == 0) continue;
        ++s.valid;
        const double norm = rays.at<double>(v, u);
        const double range = distance * norm;
        const double cosi = 1.0 / norm;
        const double rho = reflectance * cosi;  // no vignetting in these tests
        const double dm = range / 1000.0;
        const double sigma = (noise.sigma_a_mm + noise.sigma_b_mm_per_m2 * dm * dm) *
                             std::sqrt(noise.rho_ref / std::max(rho, noise.rho_floor));
        const double bias =
            noise.amplitude_bias_mm * (1 - std::min(rho, noise.rho_ref) / noise.rho_ref) +
            noise.wiggle_amplitude_mm * std::sin(2 * M_PI * range / noise.wiggle_period_mm);
        const double e = d - distance;
        sum += e;
        sum2 += e * e;
        // Along the ray, seen in z: divided by |ray|. Rounding to 1 mm adds 1/12 mm².
        pred_var += sigma * sigma / (norm * norm) + 1.0 / 12.0;
        pred_mean += bias / norm;
      }
  }
  s.mean = sum / s.valid;
  s.variance = sum2 / s.valid - s.mean * s.mean;
  s.predicted_variance = pred_var / s.valid;
  s.predicted_mean = pred_mean / s.valid;
  return s;
}

TofNoise only_depth_noise() {
  TofNoise n = TofNoise::clean();
  n.sigma_a_mm = 1.5;
  n.sigma_b_mm_per_m2 = 3.0;
  return n;
}

}  // namespace

TEST_CASE("depth noise: zero mean, sigma as configured, growing with distance",
          "[drivers][noise]") {
  const TofNoise n = only_depth_noise();
  double previous = 0;
  for (double distance : {600.0, 1200.0, 1800.0}) {
    const WallStats s = wall_stats(n, distance, 0.85);
    INFO("distance " << distance << ": mean " << s.mean << ", sd " << std::sqrt(s.variance)
                     << ", predicted sd " << std::sqrt(s.predicted_variance));
    CHECK(s.valid == s.total);
    // ~150k samples: the mean is known to ~0.01 sigma, the variance to ~1 %.
    CHECK(std::abs(s.mean) < 0.05 * std::sqrt(s.predicted_variance) + 0.02);
    CHECK(s.variance == Approx(s.predicted_variance).epsilon(0.05));
    CHECK(std::sqrt(s.variance) > previous);
    previous = std::sqrt(s.variance);
  }
}

TEST_CASE("depth noise grows as 1/sqrt(amplitude) on dark surfaces", "[drivers][noise]") {
  const TofNoise n = only_depth_noise();
  const WallStats bright = wall_stats(n, 800.0, 0.85);
  const WallStats dark = wall_stats(n, 800.0, 0.2125);  // a quarter of the return
  CHECK(dark.variance == Approx(dark.predicted_variance).epsilon(0.05));
  // sigma doubles (variance x4, up to the quantization share).
  CHECK(std::sqrt(dark.variance / bright.variance) == Approx(2.0).epsilon(0.06));
}

TEST_CASE("systematic terms: amplitude bias and wiggling shift the mean as configured",
          "[drivers][noise]") {
  TofNoise n = TofNoise::clean();
  n.amplitude_bias_mm = 6.0;
  n.wiggle_amplitude_mm = 2.0;
  for (double reflectance : {0.85, 0.3, 0.1}) {
    const WallStats s = wall_stats(n, 700.0, reflectance, 1);
    INFO("reflectance " << reflectance << ": mean " << s.mean << ", predicted "
                        << s.predicted_mean);
    // Rounding to whole mm of a smoothly varying offset averages out to within ~0.1 mm.
    CHECK(s.mean == Approx(s.predicted_mean).margin(0.15));
  }
  const WallStats dark = wall_stats(n, 700.0, 0.1, 1), white = wall_stats(n, 700.0, 0.85, 1);
  CHECK(dark.mean > white.mean + 3.0);  // dark print looks farther away
}

TEST_CASE("invalid pixels: random dropouts, out of range, too dark", "[drivers][noise]") {
  TofNoise n = TofNoise::clean();
  n.invalid_probability = 0.03;
  const WallStats s = wall_stats(n, 900.0, 0.85);
  const double dropped = 1.0 - double(s.valid) / s.total;
  CHECK(dropped == Approx(0.03).margin(0.003));

  const WallStats far = wall_stats(TofNoise::clean(), 2500.0, 0.85, 1);  // beyond 2.4 m
  CHECK(far.valid == 0);
  TofNoise dim = TofNoise::clean();
  dim.min_return = 0.01;
  CHECK(wall_stats(dim, 1000.0, 0.02, 1).valid == 0);  // 0.02 · (0.5/1)² < 0.01
  CHECK(wall_stats(dim, 1000.0, 0.85, 1).valid > 0);
}

TEST_CASE("noise is seeded: same frame number, same frame", "[drivers][noise]") {
  const SimulationConfig sim = default_simulation();
  const TofRenderer renderer(sim.camera.renderer, sim.scene);
  const Eigen::Isometry3d pose =
      pose_to_transform(sim.taught_poses[0], sim.robot.format) * sim.camera.camera_to_end;
  const Frame a = renderer.render(pose, 5), b = renderer.render(pose, 5),
              c = renderer.render(pose, 6);
  CHECK(cv::norm(a.depth, b.depth, cv::NORM_INF) == 0);
  CHECK(cv::norm(a.intensity, b.intensity, cv::NORM_INF) == 0);
  CHECK(cv::norm(a.depth, c.depth, cv::NORM_INF) > 0);
}

TEST_CASE("flying pixels appear between foreground and background at depth edges",
          "[drivers][noise]") {
  // A sphere 500 mm in front of a wall: edge pixels report ranges in between.
  TofRendererOptions o;
  o.camera = default_tof_camera_model();
  o.noise = TofNoise::clean();
  o.noise.flying_pixel_probability = 1.0;
  SimScene scene;
  BackgroundPlane wall;
  wall.normal = {0, 0, 1};
  wall.offset_mm = 1200.0;
  scene.planes.push_back(wall);
  Peach p;
  p.center_base = {0, 0, 700};
  p.radius_mm = 40;
  scene.peaches.push_back(p);
  const Frame f = TofRenderer(o, scene).render(Eigen::Isometry3d::Identity());
  int between = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const int d = f.depth.at<std::uint16_t>(v, u);
      if (d > 760 && d < 1150) ++between;  // neither the sphere (660-740) nor the wall
    }
  CHECK(between > 20);
  o.noise.flying_pixel_probability = 0.0;
  const Frame g = TofRenderer(o, scene).render(Eigen::Isometry3d::Identity());
  int between_clean = 0;
  for (int v = 0; v < g.depth.rows; ++v)
    for (int u = 0; u < g.depth.cols; ++u) {
      const int d = g.depth.at<std::uint16_t>(v, u);
      if (d > 760 && d < 1150) ++between_clean;
    }
  CHECK(between_clean == 0);
}
