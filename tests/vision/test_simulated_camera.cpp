// Detection, order and 3D lookup on frames of the simulated TOF camera (drivers/), which renders
// the board with its own ray caster, lens distortion, illumination falloff and the TOF noise
// model: order right for every roll, and the `plane` lookup several times more accurate than
// the paper's 4-neighbour interpolation.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/point_lookup.hpp"
#include "handeye/core/pose.hpp"
#include "handeye/drivers/simulation.hpp"
#include "handeye/drivers/tof_renderer.hpp"
#include "synthetic_board.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

handeye::drivers::SimScene board_scene(const handeye::BoardSpec& spec) {
  handeye::drivers::SimScene scene;
  handeye::drivers::BoardPlacement b;
  b.spec = spec;
  scene.board = b;  // board frame = base frame
  return scene;
}

}  // namespace

TEST_CASE("simulated camera: order right for every roll and tilt", "[vision][sim]") {
  const handeye::BoardSpec spec;
  const auto scene = board_scene(spec);
  handeye::drivers::TofRendererOptions options;
  const handeye::drivers::TofRenderer renderer(options, scene);
  std::uint64_t frame = 0;
  for (double tilt : {0.0, 30.0, 50.0})
    for (int roll = 0; roll < 360; roll += 30) {
      const Eigen::Isometry3d camera_to_base =
          synthetic::board_pose(spec, 650, roll * kDeg, tilt * kDeg, 0.4).inverse();
      const handeye::Frame f = renderer.render(camera_to_base, ++frame);
      const auto truth =
          handeye::drivers::true_circle_centers_pixel(*scene.board, f.camera, camera_to_base);
      const handeye::BoardDetection d = handeye::detect_board(f.intensity, spec, {}, &f.camera);
      INFO("roll " << roll << " tilt " << tilt << ": " << d.error);
      REQUIRE(d.found);
      double worst = 0;
      for (int k = 0; k < spec.circle_count(); ++k)
        worst = std::max(worst, (d.circles[k].center_px - *truth[k]).norm());
      CHECK(worst < 0.5);
    }
}

TEST_CASE("simulated camera, default noise: plane lookup beats interpolation",
          "[vision][sim][3d]") {
  const handeye::BoardSpec spec;
  const auto scene = board_scene(spec);
  const handeye::drivers::TofRenderer renderer(handeye::drivers::TofRendererOptions{}, scene);
  double sum_interp = 0, sum_plane = 0;
  int n_interp = 0, n_plane = 0;
  std::uint64_t frame = 100;
  for (int pose = 0; pose < 6; ++pose) {
    const Eigen::Isometry3d camera_to_base =
        synthetic::board_pose(spec, 500 + 60 * pose, pose * 50 * kDeg, (10 + 6 * pose) * kDeg,
                              pose * 0.9)
            .inverse();
    const handeye::Frame f = renderer.render(camera_to_base, ++frame);
    const auto truth = handeye::drivers::true_circle_centers_camera(*scene.board, camera_to_base);
    const handeye::BoardDetection d = handeye::detect_board(f.intensity, spec, {}, &f.camera);
    INFO("pose " << pose << ": " << d.error);
    REQUIRE(d.found);
    const auto interp =
        handeye::lookup_points(f.cloud, f.camera, d, handeye::LookupMethod::interpolate);
    const auto plane = handeye::lookup_points(f.cloud, f.camera, d, handeye::LookupMethod::plane);
    for (int k = 0; k < spec.circle_count(); ++k) {
      if (interp[k].point) {
        sum_interp += (*interp[k].point - truth[k]).norm();
        ++n_interp;
      }
      REQUIRE(plane[k].point);
      sum_plane += (*plane[k].point - truth[k]).norm();
      ++n_plane;
    }
  }
  REQUIRE(n_interp > 0);
  const double mean_interp = sum_interp / n_interp, mean_plane = sum_plane / n_plane;
  const double ratio = mean_interp / mean_plane;
  std::printf(
      "3D point error, default TOF noise: interpolate %.3f mm (%d points), plane %.3f mm "
      "(%d points), ratio %.2f\n",
      mean_interp, n_interp, mean_plane, n_plane, ratio);
  CHECK(mean_plane < 1.5);
  CHECK(ratio > 3.0);
}

// The origin circle is larger, so the ring the sub-pixel refinement reads the background level
// on (1.35-1.65 radii out) reaches past the board's edge on the two sides that face it. A level
// taken from there set that side's crossings inward and moved the centre by ~0.03 px towards
// the board's inside on every pose (measured: (+0.023, +0.021) px mean over the taught poses).
TEST_CASE(
    "simulated rig, clean: the origin circle next to the board's edge is located as well "
    "as the others",
    "[vision][sim]") {
  const handeye::drivers::SimulationConfig config = handeye::drivers::default_simulation();
  handeye::drivers::TofRendererOptions options = config.camera.renderer;
  options.noise = handeye::drivers::TofNoise::clean();
  options.render_color = false;
  const handeye::drivers::TofRenderer renderer(options, config.scene);
  const handeye::BoardSpec& spec = config.scene.board->spec;
  Eigen::Vector2d origin_sum = Eigen::Vector2d::Zero();
  double other_sq = 0;
  int others = 0;
  for (const auto& pose : config.taught_poses) {
    const Eigen::Isometry3d camera_to_base =
        handeye::pose_to_transform(pose, config.robot.format) * config.camera.camera_to_end;
    const handeye::Frame f = renderer.render(camera_to_base);
    const auto truth =
        handeye::drivers::true_circle_centers_pixel(*config.scene.board, f.camera, camera_to_base);
    const handeye::BoardDetection d = handeye::detect_board(f.intensity, spec, {}, &f.camera);
    REQUIRE(d.found);
    for (const handeye::DetectedCircle& c : d.circles) {
      const Eigen::Vector2d e = c.center_px - *truth[c.index];
      if (c.index == 0) {
        origin_sum += e;
      } else {
        other_sq += e.squaredNorm();
        ++others;
      }
    }
  }
  const Eigen::Vector2d origin_mean = origin_sum / static_cast<double>(config.taught_poses.size());
  const double other_rms = std::sqrt(other_sq / others);
  INFO("origin circle's mean error " << origin_mean.transpose() << " px, the others' RMS "
                                     << other_rms << " px");
  // The origin's bias was about twice the others' RMS error (then 0.014 px, now 0.005 px with
  // the drop centroid); it now lies within it (0.0026 px).
  CHECK(origin_mean.norm() < other_rms);
}
