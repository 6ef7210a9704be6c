// The default simulated rig: the taught poses are reachable and see the whole board at
// 0.5-0.9 m, the picking pose sees the peaches, and the paper's own measurement (4-neighbour
// interpolation of the cloud at the true circle centre) lands near the paper's error figures.
#include <catch2/catch.hpp>
#include <cstdio>

#include "handeye/core/depth_cloud.hpp"
#include "handeye/drivers/simulation.hpp"

using namespace handeye;
using namespace handeye::drivers;

TEST_CASE("default rig: realistic camera mount and taught poses", "[drivers][rig]") {
  const SimulationConfig sim = default_simulation();
  REQUIRE(sim.scene.board);
  const double offset = sim.camera.camera_to_end.translation().norm();
  CHECK(offset > 60.0);
  CHECK(offset < 90.0);
  // The optical axis runs roughly along the flange z axis.
  CHECK(sim.camera.camera_to_end.linear().col(2).dot(Eigen::Vector3d::UnitZ()) > 0.99);

  SimulatedRobot robot(sim.robot);
  REQUIRE(sim.taught_poses.size() == 8);
  double min_d = 1e9, max_d = 0, max_tilt = 0;
  const CameraModel& camera = sim.camera.renderer.camera;
  for (const auto& pose : sim.taught_poses) {
    const Eigen::Isometry3d end_to_base = pose_to_transform(pose, sim.robot.format);
    CHECK(robot.reachable(end_to_base));
    const Eigen::Isometry3d camera_to_base = end_to_base * sim.camera.camera_to_end;
    for (const auto& p : true_circle_centers_camera(*sim.scene.board, camera_to_base)) {
      min_d = std::min(min_d, p.z());
      max_d = std::max(max_d, p.z());
    }
    // The whole board outline is in view with a margin.
    const BoardPlacement& b = *sim.scene.board;
    const Eigen::Vector2d lo = b.spec.extent_min(), hi = b.spec.extent_max();
    for (const Eigen::Vector2d& c :
         {lo, hi, Eigen::Vector2d(lo.x(), hi.y()), Eigen::Vector2d(hi.x(), lo.y())}) {
      const auto px = camera.project(camera_to_base.inverse() *
                                     (b.board_to_base * Eigen::Vector3d(c.x(), c.y(), 0)));
      REQUIRE(px);
      CHECK(px->x() > 10);
      CHECK(px->y() > 10);
      CHECK(px->x() < camera.width - 10);
      CHECK(px->y() < camera.height - 10);
    }
    const double tilt =
        std::acos(std::abs(camera_to_base.linear().col(2).dot(b.board_to_base.linear().col(2))));
    max_tilt = std::max(max_tilt, tilt);
  }
  CHECK(min_d > 430.0);  // circle depths around the 0.5-0.9 m camera distances
  CHECK(max_d < 1000.0);
  CHECK(max_tilt > 20.0 * M_PI / 180);
  CHECK(robot.reachable(pose_to_transform(sim.picking_pose, sim.robot.format)));
  CHECK(robot.reachable(sim.robot.home_end_to_base));
}

TEST_CASE("default rig: the picking pose sees the peaches, some behind leaves", "[drivers][rig]") {
  const SimulationConfig sim = default_simulation();
  const Eigen::Isometry3d camera_to_base =
      pose_to_transform(sim.picking_pose, sim.robot.format) * sim.camera.camera_to_end;
  const CameraModel& camera = sim.camera.renderer.camera;
  int in_view = 0;
  for (const Peach& p : sim.scene.peaches) {
    const Eigen::Vector3d c = camera_to_base.inverse() * p.center_base;
    const auto px = camera.project(c);
    in_view += px && camera.contains(*px) && c.z() > 500 && c.z() < 1000;
  }
  CHECK(in_view == int(sim.scene.peaches.size()));
  CHECK(sim.scene.leaves.size() >= 3);
}

TEST_CASE("default rig: a capture through the robot sees the board the robot points at",
          "[drivers][rig]") {
  SimulationConfig sim = default_simulation();
  sim.robot.linear_speed_mm_s = 0;
  const SimulatedRig rig = make_simulated_rig(sim);
  rig.robot->connect();
  rig.camera->open();
  rig.robot->move_to(sim.taught_poses[0]);
  const Frame f = rig.camera->capture();
  CHECK(f.timestamp_ns > 0);
  CHECK(rig.camera->info().simulated);
  const Eigen::Isometry3d expected = rig.robot->end_to_base() * sim.camera.camera_to_end;
  CHECK((rig.camera->camera_to_base().matrix() - expected.matrix()).norm() < 1e-9);
  // The depth at the projected centre of circle 7 is that circle's z, to the noise.
  const auto centres = true_circle_centers_camera(*sim.scene.board, expected);
  const auto q = interpolate_cloud(f.cloud, *sim.camera.renderer.camera.project(centres[7]));
  REQUIRE(q);
  CHECK(std::abs(q->z() - centres[7].z()) < 25.0);
}

TEST_CASE("default noise: the paper's pipeline error lands near its figures (Tables 1, 3, 4)",
          "[drivers][rig][calibration]") {
  const SimulationConfig sim = default_simulation();
  const TofRenderer renderer(sim.camera.renderer, sim.scene);
  struct Band {
    double lo, hi, ex = 0, ey = 0, ez = 0, e = 0;
    int n = 0;
  };
  Band bands[] = {{0, 650}, {650, 800}, {800, 2000}};
  Band all{0, 1e9};
  const int frames_per_pose = 4;
  for (std::size_t p = 0; p < sim.taught_poses.size(); ++p) {
    const Eigen::Isometry3d camera_to_base =
        pose_to_transform(sim.taught_poses[p], sim.robot.format) * sim.camera.camera_to_end;
    const auto truth = true_circle_centers_camera(*sim.scene.board, camera_to_base);
    const auto pixels =
        true_circle_centers_pixel(*sim.scene.board, sim.camera.renderer.camera, camera_to_base);
    for (int f = 0; f < frames_per_pose; ++f) {
      const Frame frame = renderer.render(camera_to_base, 1000 * p + f);
      for (std::size_t k = 0; k < truth.size(); ++k) {
        const auto q = interpolate_cloud(frame.cloud, *pixels[k]);
        if (!q) continue;
        const Eigen::Vector3d e = *q - truth[k];
        for (Band* b : {&all, &bands[0], &bands[1], &bands[2]}) {
          if (truth[k].z() < b->lo || truth[k].z() >= b->hi) continue;
          b->ex += std::abs(e.x()), b->ey += std::abs(e.y()), b->ez += std::abs(e.z());
          b->e += e.norm(), ++b->n;
        }
      }
    }
  }
  for (Band* b : {&bands[0], &bands[1], &bands[2], &all}) {
    REQUIRE(b->n > 50);
    b->ex /= b->n, b->ey /= b->n, b->ez /= b->n, b->e /= b->n;
    std::printf(
        "camera-frame error, circle z %4.0f-%4.0f mm: n %4d  |ex| %.2f |ey| %.2f |ez| %.2f"
        "  mean |e| %.2f mm\n",
        b->lo, std::min(b->hi, 9999.0), b->n, b->ex, b->ey, b->ez, b->e);
  }
  // Z is the largest error axis; the error grows with distance; the mean error is of the
  // paper's size (3.9-4.2 mm overall, 3.95 close, 6.5 far).
  CHECK(all.ez > 2 * std::max(all.ex, all.ey));
  CHECK(bands[0].e < bands[1].e);
  CHECK(bands[1].e < bands[2].e);
  CHECK(all.e > 3.0);
  CHECK(all.e < 6.0);
  CHECK(bands[0].e > 2.5);
  CHECK(bands[2].e < 7.0);
  // Some measured circles are lost to dropouts now and then, not most.
  CHECK(all.n > 0.95 * frames_per_pose * sim.taught_poses.size() * 20);
}
