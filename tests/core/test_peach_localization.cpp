// Peach localization end to end on rendered scenes with ground truth (tests/support/
// peach_scene.hpp): centre accuracy from 0.5 to 1.2 m, the paper's Table 5 protocol, clusters,
// occlusion by leaves, frames, and the errors of bad input.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>

#include "handeye/core/color_peach_detector.hpp"
#include "handeye/core/peach_localization.hpp"
#include "handeye/core/pose.hpp"
#include "support/peach_scene.hpp"

using namespace handeye;
using handeye::test::PeachScene;
using handeye::test::ScenePeach;

namespace {

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

PeachLocalization locate(const Frame& frame) {
  return localize_peaches(frame, ColorPeachDetector(), kIdentity, std::nullopt);
}

// The located peach nearest to `truth` (camera frame), or null.
const LocalizedPeach* nearest(const PeachLocalization& l, const Eigen::Vector3d& truth) {
  const LocalizedPeach* best = nullptr;
  for (const auto& p : l.peaches)
    if (!best || (p.center_camera - truth).norm() < (best->center_camera - truth).norm()) best = &p;
  return best;
}

bool has_flag(const LocalizedPeach& p, const std::string& flag) {
  return std::find(p.flags.begin(), p.flags.end(), flag) != p.flags.end();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

TEST_CASE("a single peach is located from 0.5 to 1.2 m; the centroid sits in front of it") {
  for (double z : {500.0, 700.0, 900.0, 1200.0}) {
    PeachScene scene;
    scene.peaches.push_back({{25, -15, z}, 32.0});
    scene.seed = static_cast<unsigned>(z);
    const PeachLocalization l = locate(render(scene));
    INFO("z = " << z);
    REQUIRE(l.success);
    REQUIRE(l.peaches.size() == 1);
    const LocalizedPeach& p = l.peaches[0];
    const Eigen::Vector3d truth = scene.peaches[0].center;
    const double error = (p.center_camera - truth).norm();
    CHECK(error < 2.5);
    CHECK(p.radius == Approx(32.0).margin(2.0));
    CHECK_FALSE(p.occluded);
    CHECK(p.flags.empty());
    // The surface centroid: pixels sample the visible hemisphere uniformly in its projected
    // disc, so the mean depth of sqrt(r² - rho²) over the disc puts it 2r/3 in front of the
    // centre (a little more, as the eroded mask drops the rim).
    const double ahead = truth.norm() - p.centroid_camera.norm();
    CHECK(ahead > 0.6 * 32.0);
    CHECK(ahead < 0.85 * 32.0);
    std::printf(
        "z %6.0f mm: centre error %.2f mm, radius %.2f mm, centroid %.1f mm in front, "
        "%d points\n",
        z, error, p.radius, ahead, p.points);
  }
}

TEST_CASE("Table 5 protocol: six peaches near 875 mm, median centre error <= 2 mm") {
  // The paper's real peach positions (Table 5), one peach per capture as in the experiment.
  const Eigen::Vector3d truth[] = {{-62.557, 159.054, 872.957},  {-57.891, 162.051, 874.205},
                                   {-44.9571, 167.874, 879.576}, {-38.357, 168.2513, 879.981},
                                   {-30.957, 187.2056, 883.912}, {-48.156, 177.057, 875.954}};
  const double radii[] = {31, 34, 29, 36, 33, 30};
  std::vector<double> errors, centroid_bias;
  for (int i = 0; i < 6; ++i) {
    PeachScene scene;
    scene.peaches.push_back({truth[i], radii[i]});
    scene.seed = 100 + i;
    const PeachLocalization l = locate(render(scene));
    REQUIRE(l.peaches.size() == 1);
    errors.push_back((l.peaches[0].center_camera - truth[i]).norm());
    centroid_bias.push_back((l.peaches[0].centroid_camera - truth[i]).norm());
  }
  std::printf(
      "Table 5 protocol: median centre error %.2f mm (max %.2f), median centroid "
      "offset %.1f mm (the paper: 3.6-4.8 mm)\n",
      median(errors), *std::max_element(errors.begin(), errors.end()), median(centroid_bias));
  CHECK(median(errors) <= 2.0);
  CHECK(median(centroid_bias) > 15.0);  // why the sphere centre, not the centroid, is reported
}

TEST_CASE("a cluster of touching peaches gives one located peach each, flagged") {
  PeachScene scene;
  scene.peaches.push_back({{-36, 0, 820}, 34.0});
  scene.peaches.push_back({{34, -8, 830}, 32.0});
  scene.peaches.push_back({{0, 55, 815}, 30.0});
  const PeachLocalization l = locate(render(scene));
  REQUIRE(l.peaches.size() == 3);
  for (const ScenePeach& truth : scene.peaches) {
    const LocalizedPeach* p = nearest(l, truth.center);
    REQUIRE(p);
    INFO("peach at " << truth.center.transpose());
    CHECK((p->center_camera - truth.center).norm() < 4.0);
    CHECK(p->radius == Approx(truth.radius).margin(3.0));
  }
  int split = 0;
  for (const auto& p : l.peaches) split += has_flag(p, "split");
  CHECK(split >= 2);
}

TEST_CASE("a peach behind a leaf is located and flagged occluded") {
  PeachScene scene;
  scene.peaches.push_back({{0, 0, 800}, 35.0});
  scene.leaves.push_back({{-20, 0, 740}, 40, 16, 1.2});  // covers the left part
  const PeachLocalization l = locate(render(scene));
  REQUIRE(l.peaches.size() == 1);
  const LocalizedPeach& p = l.peaches[0];
  CHECK((p.center_camera - scene.peaches[0].center).norm() < 3.0);
  CHECK(p.occluded);
  CHECK(has_flag(p, "occluded"));
  CHECK(p.visible_fraction < 0.85);
  CHECK(p.visible_fraction > 0.1);
}

TEST_CASE("a peach cut in two by a leaf is one peach, not two") {
  PeachScene scene;
  scene.peaches.push_back({{10, 5, 780}, 36.0});
  scene.leaves.push_back({{10, 5, 720}, 60, 9, 0.0});  // a thin leaf straight across
  const PeachLocalization l = locate(render(scene));
  REQUIRE(l.peaches.size() == 1);
  const LocalizedPeach& p = l.peaches[0];
  CHECK((p.center_camera - scene.peaches[0].center).norm() < 3.0);
  CHECK(has_flag(p, "merged_fragments"));
  CHECK(p.occluded);
}

TEST_CASE("overlapping peaches at different depths are never merged") {
  PeachScene scene;
  scene.peaches.push_back({{0, 0, 700}, 34.0});    // in front
  scene.peaches.push_back({{30, 20, 800}, 36.0});  // behind, half hidden
  const PeachLocalization l = locate(render(scene));
  REQUIRE(l.peaches.size() == 2);
  const LocalizedPeach* front = nearest(l, scene.peaches[0].center);
  const LocalizedPeach* back = nearest(l, scene.peaches[1].center);
  REQUIRE(front != back);
  CHECK((front->center_camera - scene.peaches[0].center).norm() < 3.0);
  CHECK((back->center_camera - scene.peaches[1].center).norm() < 5.0);
  CHECK(back->occluded);
}

TEST_CASE("centres are carried camera -> end -> base through the given transforms") {
  PeachScene scene;
  scene.peaches.push_back({{-40, 30, 850}, 33.0});
  const Frame frame = render(scene);
  const PoseFormat f{RotationConvention::rz_ry_rx, {}};
  const double hand_eye[6] = {-2.8, 72.4, 41.5, 1.7, -1.3, 0.9};
  const double pose[6] = {100, -20, 470, -90, 0, -90};
  const Eigen::Isometry3d camera_to_end = pose_to_transform(hand_eye, f);
  const Eigen::Isometry3d end_to_base = pose_to_transform(pose, f);
  const PeachLocalization l =
      localize_peaches(frame, ColorPeachDetector(), camera_to_end, end_to_base);
  REQUIRE(l.peaches.size() == 1);
  const LocalizedPeach& p = l.peaches[0];
  REQUIRE(p.center_base.has_value());
  // Against the ground truth carried by an independent product of the two matrices.
  const Eigen::Matrix4d camera_to_base = end_to_base.matrix() * camera_to_end.matrix();
  const Eigen::Vector4d truth_base = camera_to_base * scene.peaches[0].center.homogeneous();
  CHECK((*p.center_base - truth_base.head<3>()).norm() < 2.5);
  CHECK((p.center_end - camera_to_end * p.center_camera).norm() < 1e-9);
  CHECK((*p.centroid_base - end_to_base * p.centroid_end).norm() < 1e-9);
  CHECK(p.approach_base->norm() == Approx(1.0));
  // The approach points from the camera toward the peach.
  const Eigen::Vector3d camera_origin_base = (end_to_base * camera_to_end).translation();
  CHECK(p.approach_base->dot((*p.center_base - camera_origin_base).normalized()) ==
        Approx(1.0).margin(1e-9));
}

TEST_CASE("no calibration and bad frames are errors naming the field") {
  PeachScene scene;
  scene.peaches.push_back({{0, 0, 800}, 35.0});
  const Frame frame = render(scene);
  const ColorPeachDetector detector;

  const PeachLocalization none = localize_peaches(frame, detector, std::nullopt, std::nullopt);
  CHECK_FALSE(none.success);
  REQUIRE(none.diagnostics.size() == 1);
  CHECK(none.diagnostics[0].code == "no_calibration");
  CHECK_THAT(none.diagnostics[0].message, Catch::Contains("POST /v1/calibrations/{id}/activate"));

  Frame no_color = frame;
  no_color.color = cv::Mat();
  const PeachLocalization a = localize_peaches(no_color, detector, kIdentity, std::nullopt);
  CHECK_FALSE(a.success);
  CHECK(a.diagnostics.at(0).field == "color");

  Frame small_cloud = frame;
  small_cloud.cloud = frame.cloud(cv::Rect(0, 0, 320, 240)).clone();
  const PeachLocalization b = localize_peaches(small_cloud, detector, kIdentity, std::nullopt);
  CHECK_FALSE(b.success);
  CHECK(b.diagnostics.at(0).field == "cloud");

  Frame nothing = frame;
  nothing.cloud = cv::Mat();
  nothing.depth = cv::Mat();
  const PeachLocalization c = localize_peaches(nothing, detector, kIdentity, std::nullopt);
  CHECK_FALSE(c.success);
  CHECK(c.diagnostics.at(0).field == "depth");
}

TEST_CASE("a frame with only a depth image is located through its intrinsics") {
  PeachScene scene;
  scene.peaches.push_back({{15, 40, 880}, 34.0});
  Frame frame = render(scene);
  frame.cloud = cv::Mat();  // as the CLI gets it: a 16-bit depth PNG, 1 mm steps
  const PeachLocalization l = locate(frame);
  REQUIRE(l.peaches.size() == 1);
  CHECK((l.peaches[0].center_camera - scene.peaches[0].center).norm() < 3.0);
}

TEST_CASE("the overlay marks each located peach") {
  PeachScene scene;
  scene.peaches.push_back({{0, 0, 800}, 35.0});
  const Frame frame = render(scene);
  const PeachLocalization l = locate(frame);
  const cv::Mat overlay = draw_localization_overlay(frame.color, l, frame.camera);
  REQUIRE(overlay.size() == frame.color.size());
  REQUIRE(overlay.type() == CV_8UC3);
  cv::Mat diff;
  cv::absdiff(overlay, frame.color, diff);
  const cv::Rect ring = l.peaches.at(0).box;
  CHECK(cv::countNonZero(diff.reshape(1)) > 100);
  CHECK(cv::norm(diff(cv::Rect(0, 0, 100, 100)), cv::NORM_L1) == 0.0);  // nothing far away
  (void)ring;
}
