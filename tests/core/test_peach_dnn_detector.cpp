// The learned detector with the shipped model (models/peach_detector.onnx, trained by
// scripts/train_peach_model.py on its own renderings): it finds the peaches of this suite's
// independent renderer (tests/support/peach_scene.hpp) end to end, and a missing or malformed
// model is a clear error at construction.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "handeye/core/dnn_peach_detector.hpp"
#include "handeye/core/peach_localization.hpp"
#include "support/peach_scene.hpp"

using namespace handeye;
using handeye::test::PeachScene;

namespace {

const std::string kModel = std::string(HANDEYE_SOURCE_DIR) + "/models/peach_detector.onnx";

DnnPeachDetector shipped() {
  DnnPeachDetectorOptions o;
  o.model_path = kModel;
  return DnnPeachDetector(o);
}

bool box_holds(const cv::Rect& box, const CameraModel& cam, const Eigen::Vector3d& centre) {
  const auto px = cam.project(centre);
  return px && box.contains(cv::Point(cvRound(px->x()), cvRound(px->y())));
}

}  // namespace

TEST_CASE("dnn detector: the shipped model finds single peaches from 0.5 to 1.2 m",
          "[peach][dnn]") {
  const DnnPeachDetector detector = shipped();
  for (double z : {500.0, 700.0, 900.0, 1200.0}) {
    PeachScene scene;
    scene.peaches.push_back({{25, -15, z}, 32.0});
    scene.seed = static_cast<unsigned>(z);
    const Frame frame = render(scene);
    const auto detections = detector.detect(frame.color);
    INFO("z = " << z);
    REQUIRE(detections.size() == 1);
    CHECK(box_holds(detections[0].box, scene.camera, scene.peaches[0].center));
    // Silhouette diameter 2 f r / sqrt(z² - r²) px. The model sees the image at 1/4 scale, so
    // each edge is good to one model pixel (4 px) plus the upsampling's rounding: 2 x (4 + 2).
    // Measured: the boxes come out 7-10 px wide, the 0.5 contour lies outside the rim.
    const double diameter = 2.0 * scene.camera.fx * 32.0 / std::sqrt(z * z - 32.0 * 32.0);
    CHECK(detections[0].box.width == Approx(diameter).margin(12.0));
    CHECK(detections[0].box.height == Approx(diameter).margin(12.0));
    CHECK_FALSE(detections[0].outline_pixel_accurate);
  }
}

TEST_CASE("dnn detector: end to end, the shipped model locates peaches, leaves ignored",
          "[peach][dnn]") {
  const DnnPeachDetector detector = shipped();
  PeachScene scene;
  scene.peaches.push_back({{-120, 40, 800}, 34.0});
  scene.peaches.push_back({{110, -30, 860}, 31.0});
  scene.leaves.push_back({{0, 0, 700}, 50, 20, 0.3});  // a green leaf alone, no peach behind
  const Frame frame = render(scene);
  const PeachLocalization l =
      localize_peaches(frame, detector, Eigen::Isometry3d::Identity(), std::nullopt);
  REQUIRE(l.success);
  REQUIRE(l.peaches.size() == 2);
  for (const auto& truth : scene.peaches) {
    const LocalizedPeach* best = nullptr;
    for (const auto& p : l.peaches)
      if (!best ||
          (p.center_camera - truth.center).norm() < (best->center_camera - truth.center).norm())
        best = &p;
    INFO("peach at " << truth.center.transpose());
    // A coarse outline: no silhouette fit, the free sphere fit on the depth points' range
    // residuals (the core renderer's noise, about 3 mm along the ray at 0.8 m; measured
    // 0.2-0.3 mm).
    CHECK_FALSE(best->silhouette_fit);
    CHECK((best->center_camera - truth.center).norm() < 3.0);
    CHECK(best->radius == Approx(truth.radius).margin(3.0));
    std::printf("dnn end to end: centre error %.2f mm, radius %.2f (truth %.0f), fit %s\n",
                (best->center_camera - truth.center).norm(), best->radius, truth.radius,
                best->silhouette_fit ? "silhouette" : "sphere");
  }
}

TEST_CASE("dnn detector: a missing or malformed model is an error naming the path",
          "[peach][dnn]") {
  DnnPeachDetectorOptions o;
  CHECK_THROWS_WITH(DnnPeachDetector(o), Catch::Contains("no model path"));
  o.model_path = "/nonexistent/peach.onnx";
  CHECK_THROWS_WITH(DnnPeachDetector(o), Catch::Contains("/nonexistent/peach.onnx") &&
                                             Catch::Contains("does not exist"));
  const std::string junk = std::string(HANDEYE_BINARY_DIR) + "/malformed_peach_model.onnx";
  {
    std::ofstream out(junk, std::ios::binary);
    out << "this is not an ONNX protobuf";
  }
  o.model_path = junk;
  CHECK_THROWS_WITH(DnnPeachDetector(o), Catch::Contains(junk));
  o.model_path = kModel;
  o.input_width = 4;
  CHECK_THROWS_WITH(DnnPeachDetector(o), Catch::Contains("input_width"));
}
