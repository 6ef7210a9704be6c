#include "handeye/core/board_raster.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace handeye {
namespace {

constexpr int kShift = 8;  // OpenCV drawing with 8 fractional bits
constexpr double kOne = 1 << kShift;

cv::Point fixed(const Eigen::Vector2d& mm, double px_per_mm) {
  return {static_cast<int>(std::lround((mm.x() * px_per_mm - 0.5) * kOne)),
          static_cast<int>(std::lround((mm.y() * px_per_mm - 0.5) * kOne))};
}

cv::Scalar value(Ink ink) {
  return cv::Scalar(ink == Ink::dark ? 0 : 255);
}

}  // namespace

cv::Mat rasterize_board(const BoardLayout& layout, double dpi) {
  if (!(std::isfinite(dpi) && dpi >= 10 && dpi <= 1200))
    throw std::invalid_argument("dpi: must be between 10 and 1200");
  const double s = dpi / 25.4;
  cv::Mat img(static_cast<int>(std::lround(layout.page.height_mm * s)),
              static_cast<int>(std::lround(layout.page.width_mm * s)), CV_8UC1,
              value(layout.background));
  for (const DrawnCircle& c : layout.circles)
    cv::circle(img, fixed(c.center_mm, s),
               static_cast<int>(std::lround(c.diameter_mm / 2.0 * s * kOne)), value(c.ink),
               cv::FILLED, cv::LINE_AA, kShift);
  for (const DrawnLine& l : layout.lines)
    cv::line(img, fixed(l.from_mm, s), fixed(l.to_mm, s), value(l.ink),
             std::max(1, static_cast<int>(std::lround(l.width_mm * s))), cv::LINE_AA, kShift);
  for (const DrawnText& t : layout.texts) {
    // Hershey simplex: a scale of 1 is about 22 px from baseline to cap top.
    const double scale = t.height_mm * s * 0.72 / 22.0;
    const cv::Point at(static_cast<int>(std::lround(t.baseline_left_mm.x() * s)),
                       static_cast<int>(std::lround(t.baseline_left_mm.y() * s)));
    cv::putText(img, t.text, at, cv::FONT_HERSHEY_SIMPLEX, scale, value(t.ink),
                std::max(1, static_cast<int>(std::lround(scale * 1.6))), cv::LINE_AA);
  }
  return img;
}

}  // namespace handeye
