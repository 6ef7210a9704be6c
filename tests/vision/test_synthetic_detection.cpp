// Detection and ordering on analytic renders (synthetic_board.hpp): every in-plane rotation in
// 15° steps, tilts to 50°, distances 0.3-1.2 m, square and non-square grids, both polarities,
// gradients, noise and lens distortion; and every failure case with its error.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "handeye/core/board_detection.hpp"
#include "synthetic_board.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Outcome {
  bool found = false;
  std::string error;
  double max_error_px = 0;  // over all circles, against the true projected centres
  double sum_error_px = 0;  // the same errors summed, for the printed summary
  int circles = 0;
};

// Worst and mean centre error over a test case's renders, printed so that changes to the
// detector can be compared (the assertions are the per-render bounds).
struct ErrorSummary {
  double worst = 0, sum = 0;
  int n = 0;
  void add(const Outcome& o) {
    worst = std::max(worst, o.max_error_px);
    sum += o.sum_error_px;
    n += o.circles;
  }
  void print(const char* what) const {
    std::printf("%s: centre error mean %.4f px, max %.4f px (%d circles)\n", what,
                n ? sum / n : 0.0, worst, n);
  }
};

Outcome run(const synthetic::Scene& sc, const handeye::BoardSpec& told,
            const handeye::CameraModel* camera = nullptr) {
  const cv::Mat img = synthetic::render(sc);
  const handeye::BoardDetection d = handeye::detect_board(img, told, {}, camera);
  Outcome o;
  o.found = d.found;
  o.error = d.error_code + ": " + d.error;
  if (!d.found) return o;
  const auto truth = synthetic::true_centers(sc);
  REQUIRE(d.circles.size() == truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double e = (d.circles[k].center_px - truth[k]).norm();
    o.max_error_px = std::max(o.max_error_px, e);
    o.sum_error_px += e;
    ++o.circles;
  }
  return o;
}

}  // namespace

TEST_CASE("every in-plane rotation and tilt: order right, centres within 0.1 px (clean)",
          "[vision][synthetic]") {
  synthetic::Scene sc;
  ErrorSummary summary;
  for (double tilt : {0.0, 25.0, 50.0})
    for (int roll = 0; roll < 360; roll += 15) {
      sc.board_to_camera = synthetic::board_pose(sc.spec, 600, roll * kDeg, tilt * kDeg, 0.7);
      INFO("roll " << roll << " tilt " << tilt);
      const Outcome o = run(sc, sc.spec);
      INFO(o.error);
      REQUIRE(o.found);
      CHECK(o.max_error_px <= 0.1);
      summary.add(o);
    }
  summary.print("clean renders, rolls 0-345 deg x tilts 0/25/50 deg");
}

TEST_CASE("distances 0.3 to 1.2 m", "[vision][synthetic]") {
  synthetic::Scene sc;
  ErrorSummary summary;
  for (double z : {300.0, 400.0, 600.0, 900.0, 1200.0}) {
    sc.board_to_camera = synthetic::board_pose(sc.spec, z, z < 350 ? 0.0 : 20 * kDeg, 15 * kDeg);
    INFO("distance " << z);
    const Outcome o = run(sc, sc.spec);
    INFO(o.error);
    REQUIRE(o.found);
    CHECK(o.max_error_px <= 0.1);
    summary.add(o);
  }
  summary.print("clean renders, distances 0.3-1.2 m");
}

TEST_CASE("square and non-square grids, both polarities, no cross", "[vision][synthetic]") {
  ErrorSummary summary;
  for (auto [rows, cols] : {std::pair{3, 4}, std::pair{5, 5}, std::pair{6, 4}, std::pair{2, 7}})
    for (auto pol : {handeye::BoardPolarity::dark_on_light, handeye::BoardPolarity::light_on_dark})
      for (int roll = 0; roll < 360; roll += 45) {
        synthetic::Scene sc;
        sc.spec.rows = rows;
        sc.spec.cols = cols;
        sc.spec.spacing_mm = 40;
        sc.spec.circle_diameter_mm = 18;
        sc.spec.origin_diameter_mm = 26;
        sc.spec.polarity = pol;
        sc.spec.cross = roll % 90 == 0;
        sc.board_to_camera = synthetic::board_pose(sc.spec, 550, roll * kDeg, 35 * kDeg, 2.0);
        INFO(rows << " x " << cols << " " << handeye::to_string(pol) << " roll " << roll);
        const Outcome o = run(sc, sc.spec);
        INFO(o.error);
        REQUIRE(o.found);
        CHECK(o.max_error_px <= 0.1);
        summary.add(o);
      }
  summary.print("clean renders, 4 grids x 2 polarities x 8 rolls");
}

TEST_CASE("uneven illumination, blur, noise and lens distortion keep the order",
          "[vision][synthetic]") {
  synthetic::Scene sc;
  sc.camera.k1 = -0.12;
  sc.camera.k2 = 0.05;
  sc.camera.p1 = 0.001;
  sc.gradient = 0.5;
  sc.vignetting = 0.4;
  sc.blur_sigma = 0.8;
  sc.noise_sigma = 3.0;
  ErrorSummary summary;
  for (int roll = 0; roll < 360; roll += 30) {
    sc.seed = static_cast<std::uint64_t>(roll + 1);
    sc.board_to_camera =
        synthetic::board_pose(sc.spec, 650, roll * kDeg, 40 * kDeg, roll * 0.05, {40, -20});
    INFO("roll " << roll);
    const Outcome o = run(sc, sc.spec, &sc.camera);
    INFO(o.error);
    REQUIRE(o.found);
    CHECK(o.max_error_px <= 0.3);  // noise and blur: not the clean-render bound
    summary.add(o);
  }
  summary.print("gradient, vignetting, blur 0.8, noise 3, distortion");
}

TEST_CASE("lens distortion, clean: perspective correction through the camera model",
          "[vision][synthetic]") {
  synthetic::Scene sc;
  sc.camera.k1 = -0.12;
  sc.camera.k2 = 0.05;
  ErrorSummary summary;
  for (int roll = 0; roll < 360; roll += 60) {
    sc.board_to_camera = synthetic::board_pose(sc.spec, 550, roll * kDeg, 45 * kDeg, 1.0);
    INFO("roll " << roll);
    const Outcome o = run(sc, sc.spec, &sc.camera);
    INFO(o.error);
    REQUIRE(o.found);
    CHECK(o.max_error_px <= 0.1);
    summary.add(o);
  }
  summary.print("clean renders with lens distortion, 45 deg tilt");
}

TEST_CASE("failures say why", "[vision][synthetic][errors]") {
  synthetic::Scene sc;
  sc.board_to_camera = synthetic::board_pose(sc.spec, 600, 10 * kDeg, 20 * kDeg);
  SECTION("board cut off by the image border") {
    sc.board_to_camera = synthetic::board_pose(sc.spec, 600, 0.0, 0.0, 0.0, {250, 0});
    const Outcome o = run(sc, sc.spec);
    CHECK_FALSE(o.found);
    INFO(o.error);
    CHECK(o.error.find("outside the image") != std::string::npos);
  }
  SECTION("origin not the largest") {
    synthetic::Scene printed = sc;
    printed.spec.origin_diameter_mm = printed.spec.circle_diameter_mm;
    const Outcome o = run(printed, sc.spec);
    CHECK_FALSE(o.found);
    CHECK(o.error.rfind("origin_not_found", 0) == 0);
  }
  SECTION("too many circles: the board has a row more than the spec") {
    synthetic::Scene printed = sc;
    printed.spec.rows = 5;
    printed.board_to_camera = synthetic::board_pose(printed.spec, 700, 10 * kDeg, 20 * kDeg);
    const Outcome o = run(printed, sc.spec);
    CHECK_FALSE(o.found);
    CHECK(o.error.rfind("grid_mismatch", 0) == 0);
    CHECK(o.error.find("expected 5 and 4") != std::string::npos);
  }
  SECTION("too few circles") {
    synthetic::Scene printed = sc;
    printed.spec.rows = 3;
    const Outcome o = run(printed, sc.spec);
    CHECK_FALSE(o.found);
    CHECK(o.error.rfind("too_few_circles", 0) == 0);
    CHECK(o.error.find("15 of 20") != std::string::npos);
  }
  SECTION("blurred") {
    sc.blur_sigma = 9.0;
    const Outcome o = run(sc, sc.spec);
    CHECK_FALSE(o.found);
    CHECK(o.error.rfind("too_blurred", 0) == 0);
  }
  SECTION("too dark") {
    sc.light = 12;
    sc.dark = 4;
    sc.background = 5;
    const Outcome o = run(sc, sc.spec);
    CHECK_FALSE(o.found);
    CHECK(o.error.rfind("too_dark", 0) == 0);
  }
  SECTION("mirrored view of a non-square board") {
    // Seen through from behind: board z toward the camera.
    sc.board_to_camera = synthetic::board_pose(sc.spec, 600, 0.3, M_PI);
    const Outcome o = run(sc, sc.spec);
    CHECK_FALSE(o.found);
    CHECK(o.error.rfind("mirrored", 0) == 0);
  }
}
