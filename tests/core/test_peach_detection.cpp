// The colour detector on rendered scenes (tests/support/peach_scene.hpp): one detection per
// peach, touching peaches separated, leaves and background ignored, bad input refused.
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "handeye/core/color_peach_detector.hpp"
#include "support/peach_scene.hpp"

using namespace handeye;
using handeye::test::PeachScene;

namespace {

bool box_holds(const cv::Rect& box, const CameraModel& cam, const Eigen::Vector3d& centre) {
  const auto px = cam.project(centre);
  return px && box.contains(cv::Point(cvRound(px->x()), cvRound(px->y())));
}

}  // namespace

TEST_CASE("colour detector finds a single peach with a tight box and a round-shape score") {
  PeachScene scene;
  scene.peaches.push_back({{20, -10, 800}, 35.0});
  const Frame frame = render(scene);
  const auto detections = ColorPeachDetector().detect(frame.color);
  REQUIRE(detections.size() == 1);
  const PeachDetection& d = detections[0];
  CHECK(box_holds(d.box, scene.camera, scene.peaches[0].center));
  // Silhouette radius f·r/sqrt(z² - r²) ≈ 25 px: the box is about 50 px wide.
  CHECK(d.box.width == Approx(50).margin(4));
  CHECK(d.box.height == Approx(50).margin(4));
  CHECK(d.score > 0.9);
  CHECK_FALSE(d.split);
  CHECK_FALSE(d.truncated);
  CHECK(d.mask.size() == d.box.size());
}

TEST_CASE("colour detector separates touching peaches instead of merging them") {
  PeachScene scene;
  // Side by side at one depth, touching in the image (centres 64 mm apart, radii 33 mm).
  scene.peaches.push_back({{-32, 0, 850}, 33.0});
  scene.peaches.push_back({{32, 0, 850}, 33.0});
  const Frame frame = render(scene);
  const auto detections = ColorPeachDetector().detect(frame.color);
  REQUIRE(detections.size() == 2);
  for (const auto& p : scene.peaches) {
    int holders = 0;
    for (const auto& d : detections) holders += box_holds(d.box, scene.camera, p.center);
    CHECK(holders == 1);
  }
  for (const auto& d : detections) CHECK(d.split);
}

TEST_CASE("colour detector ignores leaves, bark-coloured background and tiny specks") {
  PeachScene scene;
  scene.leaves.push_back({{0, 0, 700}, 50, 20, 0.3});
  scene.background_bgr = cv::Vec3b(70, 78, 88);  // grey-brown bark
  Frame frame = render(scene);
  cv::circle(frame.color, {100, 100}, 3, cv::Scalar(40, 80, 215), cv::FILLED);  // 30 px speck
  CHECK(ColorPeachDetector().detect(frame.color).empty());
}

TEST_CASE("colour detector flags a peach cut by the image border") {
  PeachScene scene;
  scene.peaches.push_back({{-380, 0, 700}, 35.0});  // centre at u ≈ 10 px: half outside
  const Frame frame = render(scene);
  const auto detections = ColorPeachDetector().detect(frame.color);
  REQUIRE(detections.size() == 1);
  CHECK(detections[0].truncated);
  CHECK(detections[0].box.x == 0);
}

TEST_CASE("colour detector refuses bad images and bad options, naming them") {
  ColorPeachDetector detector;
  CHECK_THROWS_WITH(detector.detect(cv::Mat()), Catch::Contains("color image"));
  CHECK_THROWS_WITH(detector.detect(cv::Mat::zeros(10, 10, CV_8UC1)), Catch::Contains("CV_8UC3"));
  ColorPeachDetectorOptions o;
  o.saturation_min = 300;
  CHECK_THROWS_WITH(ColorPeachDetector(o), Catch::Contains("saturation_min"));
}
