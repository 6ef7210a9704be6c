// Detection, order and 3D lookup on frames of the simulated TOF camera (drivers/), which renders
// the board with its own ray caster, lens distortion, illumination falloff and the TOF noise
// model: order right for every roll, and the `plane` lookup several times more accurate than
// the paper's 4-neighbour interpolation.
#include <algorithm>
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

// Clean frames (no noise, no colour) of the default rig at its taught poses: `f` gets the board's
// spec, the true centre pixels (by circle index) and the detection of each frame.
template <typename F>
void for_each_clean_taught_frame(F&& f) {
  const handeye::drivers::SimulationConfig config = handeye::drivers::default_simulation();
  handeye::drivers::TofRendererOptions options = config.camera.renderer;
  options.noise = handeye::drivers::TofNoise::clean();
  options.render_color = false;
  const handeye::drivers::TofRenderer renderer(options, config.scene);
  const handeye::BoardSpec& spec = config.scene.board->spec;
  for (const auto& pose : config.taught_poses) {
    const Eigen::Isometry3d camera_to_base =
        handeye::pose_to_transform(pose, config.robot.format) * config.camera.camera_to_end;
    const handeye::Frame frame = renderer.render(camera_to_base);
    const auto truth = handeye::drivers::true_circle_centers_pixel(*config.scene.board,
                                                                   frame.camera, camera_to_base);
    const handeye::BoardDetection d =
        handeye::detect_board(frame.intensity, spec, {}, &frame.camera);
    REQUIRE(d.found);
    f(spec, truth, d);
  }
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
  Eigen::Vector2d origin_sum = Eigen::Vector2d::Zero();
  double other_sq = 0;
  int others = 0, frames = 0;
  for_each_clean_taught_frame(
      [&](const handeye::BoardSpec&, const auto& truth, const handeye::BoardDetection& d) {
        ++frames;
        for (const handeye::DetectedCircle& c : d.circles) {
          const Eigen::Vector2d e = c.center_px - *truth[c.index];
          if (c.index == 0) {
            origin_sum += e;
          } else {
            other_sq += e.squaredNorm();
            ++others;
          }
        }
      });
  const Eigen::Vector2d origin_mean = origin_sum / static_cast<double>(frames);
  const double other_rms = std::sqrt(other_sq / others);
  INFO("origin circle's mean error " << origin_mean.transpose() << " px, the others' RMS "
                                     << other_rms << " px");
  // The origin's bias was about twice the others' RMS error (then 0.014 px, now 0.005 px with
  // the drop centroid); it now lies within it (0.0026 px; 0.0003 px against
  // 0.0032 px with the renderer's 12 x 12 edge sub-samples).
  CHECK(origin_mean.norm() < other_rms);
}

TEST_CASE(
    "simulated rig, clean: the corner circles are not pulled toward the pattern's centre "
    "(the board's image scale is right)",
    "[vision][sim]") {
  // A shrunken image of the corner circles reads as a board farther away: the camera->end
  // translation along the view took ~0.03 mm from 0.003 px. With 6 x 6 sub-samples per print-edge
  // pixel the renderer's coverage steps left the corners 0.002-0.004 px inward at half the taught
  // poses (0.0017 px on average); 12 x 12 leaves a scatter of either sign.
  double radial_sum = 0;  // outward from the pattern's centre, px
  int n = 0, frames = 0;
  for_each_clean_taught_frame(
      [&](const handeye::BoardSpec& spec, const auto& truth, const handeye::BoardDetection& d) {
        ++frames;
        const std::vector<int> corners = spec.corner_indices();
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        int visible = 0;
        for (const auto& t : truth)
          if (t) {
            centre += *t;
            ++visible;
          }
        centre /= visible;
        for (const handeye::DetectedCircle& c : d.circles) {
          if (std::find(corners.begin(), corners.end(), c.index) == corners.end()) continue;
          const Eigen::Vector2d out = (*truth[c.index] - centre).normalized();
          radial_sum += (c.center_px - *truth[c.index]).dot(out);
          ++n;
        }
      });
  REQUIRE(n == 4 * frames);
  const double radial_mean = radial_sum / n;
  INFO("corner circles' mean radial error " << radial_mean << " px");
  CHECK(std::abs(radial_mean) < 0.0008);
}
