// The printable board: SVG and PDF parsed back give every circle at true scale; the PNG shows
// the circle centres at the expected pixels; the default board fits A4 and the default camera
// sees it whole from 0.4 to 0.9 m.
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "handeye/api/board_document.hpp"
#include "handeye/core/board_layout.hpp"
#include "handeye/core/board_pdf.hpp"
#include "handeye/core/board_raster.hpp"
#include "handeye/core/board_svg.hpp"
#include "handeye/core/camera_model.hpp"

namespace {

// Expected circle k in page mm: the grid of the spec, centred on the page.
Eigen::Vector2d expected_mm(const handeye::BoardSpec& s, double page_w, double page_h, int k) {
  const double r = std::max(s.origin_diameter_mm, s.circle_diameter_mm) / 2.0 + s.margin_mm;
  const double w = (s.cols - 1) * s.spacing_mm + 2 * r, h = (s.rows - 1) * s.spacing_mm + 2 * r;
  return {(page_w - w) / 2 + r + (k % s.cols) * s.spacing_mm,
          (page_h - h) / 2 + r + (k / s.cols) * s.spacing_mm};
}

}  // namespace

TEST_CASE("default board fits A4 landscape and the default camera sees it at 0.4-0.9 m",
          "[vision][board]") {
  const handeye::BoardSpec s;
  const handeye::BoardLayout layout = handeye::layout_board(s);
  CHECK(layout.page.width_mm == Approx(297.0));
  CHECK(layout.page.height_mm == Approx(210.0));
  CHECK(layout.ruler_length_mm == Approx(100.0));
  const handeye::CameraModel cam;
  for (double z : {400.0, 900.0}) {
    const Eigen::Vector2d lo = s.extent_min(), hi = s.extent_max();
    const Eigen::Vector3d centre((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, 0);
    for (double x : {lo.x(), hi.x()})
      for (double y : {lo.y(), hi.y()}) {
        const auto p = cam.project(Eigen::Vector3d(x, y, 0) - centre + Eigen::Vector3d(0, 0, z));
        REQUIRE(p);
        CHECK(cam.contains(*p));
      }
    // Smallest circle still about 16 px across at 0.9 m.
    CHECK(cam.fx * s.circle_diameter_mm / z > 15.0);
  }
}

TEST_CASE("SVG parsed back: every circle at true scale", "[vision][board]") {
  handeye::BoardSpec s;
  const std::string svg = handeye::board_svg(handeye::layout_board(s));
  CHECK(svg.find("width=\"297.0000mm\" height=\"210.0000mm\"") != std::string::npos);
  const std::regex circle(
      "<circle id=\"circle-(\\d+)\" cx=\"([0-9.]+)\" cy=\"([0-9.]+)\" r=\"([0-9.]+)\"");
  int count = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator();
       ++it, ++count) {
    const int k = std::stoi((*it)[1]);
    const Eigen::Vector2d e = expected_mm(s, 297, 210, k);
    CHECK(std::stod((*it)[2]) == Approx(e.x()).margin(1e-3));
    CHECK(std::stod((*it)[3]) == Approx(e.y()).margin(1e-3));
    CHECK(2 * std::stod((*it)[4]) == Approx(s.circle_diameter(k)).margin(1e-3));
  }
  CHECK(count == 20);
  CHECK(svg.find(">19</text>") != std::string::npos);  // index numbers
  CHECK((svg.find(">100 mm</text>") != std::string::npos ||
         svg.find(">100</text>") != std::string::npos));  // ruler label
}

TEST_CASE("PDF parsed back: Bézier circles at true scale, Helvetica text", "[vision][board]") {
  handeye::BoardSpec s;
  s.rows = 3;
  s.cols = 4;
  s.page = "A5";
  s.spacing_mm = 40;
  s.circle_diameter_mm = 20;
  s.origin_diameter_mm = 30;
  const std::string pdf = handeye::board_pdf(handeye::layout_board(s));
  REQUIRE(pdf.rfind("%PDF-1.4", 0) == 0);
  CHECK(pdf.find("/BaseFont /Helvetica") != std::string::npos);
  // A5 landscape in points.
  CHECK(pdf.find("/MediaBox [0 0 595.2756 419.5276]") != std::string::npos);
  // The xref offset points at "xref".
  const auto sx = pdf.rfind("startxref\n");
  const std::size_t xref = std::stoul(pdf.substr(sx + 10));
  CHECK(pdf.compare(xref, 4, "xref") == 0);
  // Each circle: "x+r y m" then four "c" segments; centre and radius from the anchors.
  std::istringstream in(pdf);
  std::string line;
  int count = 0, k = -1;
  std::vector<double> anchors;
  while (std::getline(in, line)) {
    if (line.rfind("% circle ", 0) == 0) {
      k = std::stoi(line.substr(9));
      anchors.clear();
      continue;
    }
    if (k < 0) continue;
    std::istringstream l(line);
    std::vector<double> v;
    double x;
    while (l >> x) v.push_back(x);
    if (line.size() > 2 && line.substr(line.size() - 2) == " m") anchors = {v[0], v[1]};
    if (line.size() > 2 && line.substr(line.size() - 2) == " c") {
      anchors.push_back(v[4]);
      anchors.push_back(v[5]);
    }
    if (line == "f") {
      REQUIRE(anchors.size() == 10);  // start + 4 segment ends (back to the start)
      const double cx = (anchors[0] + anchors[4]) / 2, cy = (anchors[3] + anchors[7]) / 2;
      const double r = (anchors[0] - anchors[4]) / 2;
      const Eigen::Vector2d e = expected_mm(s, 210, 148, k);
      CHECK(cx == Approx(e.x()).margin(1e-3));
      CHECK(cy == Approx(e.y()).margin(1e-3));
      CHECK(2 * r == Approx(s.circle_diameter(k)).margin(1e-3));
      ++count;
      k = -1;
    }
  }
  CHECK(count == 12);
}

TEST_CASE("PNG: circle centres at the expected pixels", "[vision][board]") {
  const handeye::BoardSpec s;
  const double dpi = 100;
  const cv::Mat img = handeye::rasterize_board(handeye::layout_board(s), dpi);
  CHECK(img.cols == 1169);
  CHECK(img.rows == 827);
  // Centroid of each dark disc (crosses and labels are symmetric or outside): darkness-weighted.
  const double px = dpi / 25.4;
  for (int k = 0; k < s.circle_count(); ++k) {
    const Eigen::Vector2d e = expected_mm(s, 297, 210, k) * px - Eigen::Vector2d(0.5, 0.5);
    const int r = static_cast<int>(s.circle_diameter(k) / 2 * px) + 3;
    double sw = 0, su = 0, sv = 0;
    for (int v = static_cast<int>(e.y()) - r; v <= static_cast<int>(e.y()) + r; ++v)
      for (int u = static_cast<int>(e.x()) - r; u <= static_cast<int>(e.x()) + r; ++u) {
        if (std::hypot(u - e.x(), v - e.y()) > r) continue;
        const double w = 255 - img.at<uchar>(v, u);
        sw += w;
        su += w * u;
        sv += w * v;
      }
    INFO("circle " << k);
    CHECK(su / sw == Approx(e.x()).margin(0.1));
    CHECK(sv / sw == Approx(e.y()).margin(0.1));
  }
}

TEST_CASE("board document round trip and field-named errors", "[vision][board]") {
  handeye::BoardSpec s;
  s.rows = 6;
  s.polarity = handeye::BoardPolarity::light_on_dark;
  const auto back = handeye::api::parse_board_document(handeye::api::board_document_to_json(s));
  REQUIRE(back.ok());
  CHECK(back.value->rows == 6);
  CHECK(back.value->polarity == handeye::BoardPolarity::light_on_dark);
  const auto bad = handeye::api::parse_board_document(
      handeye::api::Json::parse(R"({"rows": "four", "spacing_mm": -1, "colour": 1,
                                    "polarity": "grey"})"),
      "board");
  REQUIRE_FALSE(bad.ok());
  const std::string text = handeye::api::format_errors(bad.errors);
  CHECK(text.find("board.rows") != std::string::npos);
  CHECK(text.find("board.colour") != std::string::npos);
  CHECK(text.find("board.polarity") != std::string::npos);
  const auto invalid = handeye::api::parse_board_document(
      handeye::api::Json::parse(R"({"origin_diameter_mm": 26})"), "board");
  REQUIRE_FALSE(invalid.ok());
  CHECK(handeye::api::format_errors(invalid.errors).find("board.origin_diameter_mm") !=
        std::string::npos);
  const auto page =
      handeye::api::parse_board_document(handeye::api::Json::parse(R"({"page": "A7"})"), "board");
  REQUIRE_FALSE(page.ok());
  CHECK(handeye::api::format_errors(page.errors).find("board.page") != std::string::npos);
}
