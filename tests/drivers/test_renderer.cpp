// Renderer geometry against closed forms: projection, depth of a plane, distortion round trip,
// antialiased circle centroids on the projected centres.
#include <catch2/catch.hpp>
#include <cmath>

#include "handeye/core/depth_cloud.hpp"
#include "handeye/drivers/device_error.hpp"
#include "handeye/drivers/simulation.hpp"
#include "handeye/drivers/tof_renderer.hpp"

using namespace handeye;
using namespace handeye::drivers;

namespace {

Eigen::Isometry3d transform(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = r;
  x.translation() = t;
  return x;
}

// Camera at the base origin looking along base +z (camera frame = base frame).
const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

// A board facing the camera (board z = camera z) at `distance`, its grid centred on the axis,
// turned by `yaw` about the board normal and tilted by `tilt` about the board x axis.
BoardPlacement facing_board(double distance, double tilt = 0.0, double yaw = 0.0) {
  BoardPlacement b;
  const Eigen::Vector3d centre((b.spec.cols - 1) * b.spec.spacing_mm / 2,
                               (b.spec.rows - 1) * b.spec.spacing_mm / 2, 0);
  const Eigen::Matrix3d r = rotation_x(tilt) * rotation_z(yaw);
  b.board_to_base = transform(r, Eigen::Vector3d(0, 0, distance) - r * centre);
  return b;
}

TofRendererOptions clean_options(const CameraModel& camera) {
  TofRendererOptions o;
  o.camera = camera;
  o.noise = TofNoise::clean();
  return o;
}

CameraModel pinhole() {
  CameraModel c;
  c.fx = c.fy = 570.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

}  // namespace

TEST_CASE("a known 3D point renders at its projected pixel", "[drivers][renderer]") {
  // A small sphere: the nearest-depth pixel of its image is where its centre projects.
  const CameraModel camera = default_tof_camera_model();
  SimScene scene;
  Peach p;
  p.center_base = Eigen::Vector3d(-140.0, 95.0, 700.0);
  p.radius_mm = 25.0;
  scene.peaches.push_back(p);
  const TofRenderer renderer(clean_options(camera), scene);
  const Frame f = renderer.render(kIdentity);

  const Eigen::Vector2d expected = *camera.project(p.center_base);
  // Centroid of the sphere's silhouette (valid depth) approximates the projected centre.
  double su = 0, sv = 0, n = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u)
      if (f.depth.at<std::uint16_t>(v, u) != 0) su += u, sv += v, n += 1;
  REQUIRE(n > 100);
  CHECK(std::abs(su / n - expected.x()) < 0.5);
  CHECK(std::abs(sv / n - expected.y()) < 0.5);
  // The cloud point at the projected pixel lies on the sphere, facing the camera.
  const auto q = interpolate_cloud(f.cloud, expected);
  REQUIRE(q);
  CHECK(std::abs((*q - p.center_base).norm() - p.radius_mm) < 1.0);
  CHECK(q->z() < p.center_base.z());
}

TEST_CASE("rendered depth equals the analytic distance to a tilted board", "[drivers][renderer]") {
  const CameraModel camera = default_tof_camera_model();
  SimScene scene;
  scene.board = facing_board(650.0, 25.0 * M_PI / 180, 10.0 * M_PI / 180);
  const TofRenderer renderer(clean_options(camera), scene);
  const Frame f = renderer.render(kIdentity);

  const Eigen::Vector3d n = scene.board->board_to_base.linear().col(2);
  const Eigen::Vector3d p0 = scene.board->board_to_base.translation();
  int checked = 0;
  double worst = 0;
  for (int v = 0; v < camera.height; v += 7)
    for (int u = 0; u < camera.width; u += 7) {
      const std::uint16_t d = f.depth.at<std::uint16_t>(v, u);
      if (d == 0) continue;
      const Eigen::Vector3d ray = camera.ray(Eigen::Vector2d(u, v));
      const double z = n.dot(p0) / n.dot(ray);  // ray (x, y, 1) meets the print plane at t = z
      const Eigen::Vector3d board = scene.board->board_to_base.inverse() * (z * ray);
      const Eigen::Vector2d lo = scene.board->spec.extent_min(),
                            hi = scene.board->spec.extent_max();
      if (board.x() < lo.x() + 2 || board.y() < lo.y() + 2 || board.x() > hi.x() - 2 ||
          board.y() > hi.y() - 2)
        continue;  // away from the board edge, where the plate's sides show
      worst = std::max(worst, std::abs(d - z));
      ++checked;
    }
  REQUIRE(checked > 500);
  CHECK(worst <= 0.5 + 1e-9);  // 1 mm quantization, nothing else
}

TEST_CASE("the ray table and cloud invert the distorted projection", "[drivers][renderer]") {
  const CameraModel camera = default_tof_camera_model();
  REQUIRE(camera.has_distortion());
  const cv::Mat rays = ray_table(camera);
  double worst = 0;
  for (int v = 0; v < camera.height; v += 11)
    for (int u = 0; u < camera.width; u += 13) {
      const cv::Vec2d r = rays.at<cv::Vec2d>(v, u);
      const auto back = camera.project(Eigen::Vector3d(r[0], r[1], 1.0) * 800.0);
      REQUIRE(back);
      worst = std::max(worst, (*back - Eigen::Vector2d(u, v)).norm());
    }
  CHECK(worst < 1e-6);

  // A wall: each cloud point projects back onto its own pixel.
  SimScene scene;
  BackgroundPlane wall;
  wall.normal = {0, 0, 1};
  wall.offset_mm = 900.0;
  scene.planes.push_back(wall);
  const Frame f = TofRenderer(clean_options(camera), scene).render(kIdentity);
  double worst_cloud = 0;
  for (int v = 0; v < camera.height; v += 17)
    for (int u = 0; u < camera.width; u += 19) {
      const cv::Vec3f p = f.cloud.at<cv::Vec3f>(v, u);
      REQUIRE(std::isfinite(p[2]));
      CHECK(p[2] == Approx(900.0).margin(0.5));
      const auto back = camera.project(Eigen::Vector3d(p[0], p[1], p[2]));
      worst_cloud = std::max(worst_cloud, (*back - Eigen::Vector2d(u, v)).norm());
    }
  CHECK(worst_cloud < 1e-3);  // float storage of the cloud
}

namespace {

// Darkness-weighted centroid of the intensity image in a disc around `near`.
Eigen::Vector2d dark_centroid(const cv::Mat& intensity, const Eigen::Vector2d& near, double radius,
                              double background) {
  double su = 0, sv = 0, sw = 0;
  for (int v = int(near.y() - radius) - 1; v <= int(near.y() + radius) + 1; ++v)
    for (int u = int(near.x() - radius) - 1; u <= int(near.x() + radius) + 1; ++u) {
      if ((Eigen::Vector2d(u, v) - near).norm() > radius) continue;
      const double w = std::max(0.0, background - intensity.at<std::uint8_t>(v, u));
      su += w * u, sv += w * v, sw += w;
    }
  return {su / sw, sv / sw};
}

void check_centroids(const CameraModel& camera, double distance, double worst_allowed) {
  SimScene scene;
  scene.board = facing_board(distance, 0.0, 4.0 * M_PI / 180);
  TofRendererOptions o = clean_options(camera);
  o.amplitude_falloff_exponent = 0.0;  // a uniform background level around every circle
  const TofRenderer renderer(o, scene);
  const Frame f = renderer.render(kIdentity);
  const auto centres = true_circle_centers_pixel(*scene.board, camera, kIdentity);
  const double background = 255.0 * scene.board->light_reflectance;
  const double px_per_mm = camera.fx / distance;
  double worst = 0;
  for (int k = 0; k < scene.board->spec.circle_count(); ++k) {
    REQUIRE(centres[k]);
    // The window holds the whole circle and nothing of its neighbours or the board edge.
    const double radius = (scene.board->spec.circle_diameter(k) / 2 + 5.0) * px_per_mm;
    const Eigen::Vector2d c = dark_centroid(f.intensity, *centres[k], radius, background);
    worst = std::max(worst, (c - *centres[k]).norm());
  }
  INFO("distance " << distance << " mm, worst centroid error " << worst << " px");
  CHECK(worst <= worst_allowed);
}

}  // namespace

TEST_CASE("antialiased circles: the intensity centroid sits on the projected centre",
          "[drivers][renderer]") {
  // Pinhole camera: the image of a small fronto-parallel circle is a circle around the
  // projected centre, so only the antialiasing can move the centroid.
  check_centroids(pinhole(), 500.0, 0.1);
  check_centroids(pinhole(), 900.0, 0.1);
  // With the default lens distortion the image is slightly warped; still well inside 0.1 px.
  check_centroids(default_tof_camera_model(), 600.0, 0.1);
}

TEST_CASE("the print follows polarity and puts a light cross in each circle",
          "[drivers][renderer]") {
  SimScene scene;
  scene.board = facing_board(500.0);
  const CameraModel camera = pinhole();
  const TofRendererOptions o = clean_options(camera);
  const auto centres = true_circle_centers_pixel(*scene.board, camera, kIdentity);
  const Frame dark = TofRenderer(o, scene).render(kIdentity);
  // Circle 1: between its centre (cross) and its rim along the board x axis (no cross) the
  // print is dark; the cross centre is light.
  const Eigen::Vector2d c1 = *centres[1];
  const double ring = 0.35 * scene.board->spec.circle_diameter_mm * camera.fx / 500.0;
  CHECK(dark.intensity.at<std::uint8_t>(int(std::lround(c1.y())), int(std::lround(c1.x() + ring))) <
        60);
  CHECK(dark.intensity.at<std::uint8_t>(int(std::lround(c1.y())), int(std::lround(c1.x()))) > 60);
  scene.board->spec.polarity = BoardPolarity::light_on_dark;
  const Frame light = TofRenderer(o, scene).render(kIdentity);
  CHECK(light.intensity.at<std::uint8_t>(int(std::lround(c1.y())),
                                         int(std::lround(c1.x() + ring))) > 150);
}

TEST_CASE("the colour image shows peaches orange-red and leaves green", "[drivers][renderer]") {
  const SimulationConfig sim = default_simulation();
  TofRendererOptions o = sim.camera.renderer;
  o.noise = TofNoise::clean();
  const TofRenderer renderer(o, sim.scene);
  const Eigen::Isometry3d camera_to_base =
      pose_to_transform(sim.picking_pose, sim.robot.format) * sim.camera.camera_to_end;
  const Frame f = renderer.render(camera_to_base);
  REQUIRE(f.color.type() == CV_8UC3);
  REQUIRE(f.color.size() == f.depth.size());
  int peach_pixels = 0;
  for (const Peach& p : sim.scene.peaches) {
    const auto px = o.camera.project(camera_to_base.inverse() * p.center_base);
    REQUIRE(px);
    if (!o.camera.contains(*px)) continue;
    const cv::Vec3b bgr = f.color.at<cv::Vec3b>(int(px->y()), int(px->x()));
    // A peach centre is either peach-coloured (red dominates green and blue) or hidden by a
    // green leaf.
    const bool peach = bgr[2] > bgr[1] && bgr[2] > bgr[0] + 60;
    const bool leaf = bgr[1] > bgr[2] && bgr[1] > bgr[0];
    CHECK((peach || leaf));
    peach_pixels += peach;
  }
  CHECK(peach_pixels >= 4);
}

TEST_CASE("renderer rejects bad options with the field named", "[drivers][renderer]") {
  TofRendererOptions o;
  o.camera.fx = -1;
  try {
    TofRenderer r(o, SimScene{});
    FAIL("no error");
  } catch (const DeviceError& e) {
    CHECK(e.code() == DeviceErrorCode::invalid_argument);
    CHECK(std::string(e.what()).find("fx") != std::string::npos);
  }
  TofRendererOptions p;
  p.noise.invalid_probability = 2.0;
  CHECK_THROWS_AS(TofRenderer(p, SimScene{}), DeviceError);
  SimScene s;
  s.board = BoardPlacement{};
  s.board->spec.rows = 1;
  try {
    TofRenderer r(TofRendererOptions{}, s);
    FAIL("no error");
  } catch (const DeviceError& e) {
    CHECK(std::string(e.what()).find("rows") != std::string::npos);
  }
}
