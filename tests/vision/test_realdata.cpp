// Real photographs (ros-industrial modified circle grid, 10 x 10 dark dots, larger origin dot,
// cluttered background, no crosses): every centre found, the origin is index 0, the order is
// one consistent grid with the handedness of circle_order.hpp.
#include <catch2/catch.hpp>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/circle_order.hpp"
#include "support/skip.hpp"

namespace {

const std::string kDir = HANDEYE_SHARED_DIR "/realdata/ros-industrial-modified-circle-grid/";

handeye::BoardSpec ros_board() {
  handeye::BoardSpec s;
  s.rows = 10;
  s.cols = 10;
  s.spacing_mm = 25.4;
  s.circle_diameter_mm = 10.0;
  s.origin_diameter_mm = 20.0;
  s.cross = false;
  return s;
}

}  // namespace

TEST_CASE("real photographs: all 100 centres, origin first, one consistent grid",
          "[vision][real]") {
  if (!std::filesystem::exists(kDir + "test_set_10x10/images/0.png"))
    HANDEYE_SKIP("shared real data not present: " HANDEYE_SHARED_DIR "/realdata");
  const handeye::BoardSpec spec = ros_board();
  for (int i = 0; i < 15; ++i) {
    const std::string path = kDir + "test_set_10x10/images/" + std::to_string(i) + ".png";
    INFO(path);
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    REQUIRE(!img.empty());
    const handeye::BoardDetection d = handeye::detect_board(img, spec);
    INFO(d.error);
    REQUIRE(d.found);
    REQUIRE(d.circles.size() == 100);
    // The origin is the largest dot, about twice the diameter of the others.
    std::vector<double> diam;
    for (const auto& c : d.circles) diam.push_back(c.diameter_px);
    std::vector<double> others(diam.begin() + 1, diam.end());
    std::nth_element(others.begin(), others.begin() + 49, others.end());
    CHECK(diam[0] > 1.6 * others[49]);
    // Handedness relative to the printed side.
    const auto p = [&](int k) { return d.circles[k].center_px; };
    CHECK(handeye::cross2(p(1) - p(0), p(10) - p(0)) > 0);
    // Rows and columns monotone.
    for (int r = 0; r < 10; ++r)
      for (int c = 0; c + 1 < 10; ++c) {
        CHECK((p(r * 10 + c + 1) - p(r * 10 + c)).dot(p(1) - p(0)) > 0);
        CHECK((p((c + 1) * 10 + r) - p(c * 10 + r)).dot(p(10) - p(0)) > 0);
      }
    // A homography board -> image fitted independently here fits every centre closely.
    std::vector<cv::Point2d> board, image;
    for (int k = 0; k < 100; ++k) {
      board.emplace_back((k % 10) * 25.4, (k / 10) * 25.4);
      image.emplace_back(p(k).x(), p(k).y());
    }
    const cv::Mat h = cv::findHomography(board, image, 0);
    double worst = 0;
    for (int k = 0; k < 100; ++k) {
      const cv::Mat q = h * (cv::Mat_<double>(3, 1) << board[k].x, board[k].y, 1.0);
      worst = std::max(worst, std::hypot(q.at<double>(0) / q.at<double>(2) - image[k].x,
                                         q.at<double>(1) / q.at<double>(2) - image[k].y));
    }
    // The real lens is not distortion-free and the board sometimes sits in an image corner, so a
    // single homography leaves up to ~0.16 spacing there; a misordered centre is off by >= 1.
    CHECK(worst < 0.25 * d.spacing_px);
  }
}
