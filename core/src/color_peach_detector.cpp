#include "handeye/core/color_peach_detector.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace handeye {
namespace {

void require_in(int value, int lo, int hi, const char* field) {
  if (value < lo || value > hi)
    throw std::invalid_argument(std::string("color detector option ") + field + " = " +
                                std::to_string(value) + ": must be in [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

}  // namespace

ColorPeachDetector::ColorPeachDetector(ColorPeachDetectorOptions options)
    : options_(std::move(options)) {
  require_in(options_.hue_from, 0, 179, "hue_from");
  require_in(options_.hue_to, 0, 179, "hue_to");
  require_in(options_.saturation_min, 0, 255, "saturation_min");
  require_in(options_.value_min, 0, 255, "value_min");
  require_in(options_.morphology_radius_px, 0, 50, "morphology_radius_px");
}

cv::Mat ColorPeachDetector::foreground(const cv::Mat& color) const {
  if (color.empty() || color.type() != CV_8UC3)
    throw std::invalid_argument("color image: expected a non-empty 8-bit BGR (CV_8UC3) image");
  cv::Mat hsv;
  cv::cvtColor(color, hsv, cv::COLOR_BGR2HSV);
  cv::Mat mask;
  const cv::Scalar low_sv(0, options_.saturation_min, options_.value_min);
  if (options_.hue_from <= options_.hue_to) {
    cv::inRange(hsv, cv::Scalar(options_.hue_from, low_sv[1], low_sv[2]),
                cv::Scalar(options_.hue_to, 255, 255), mask);
  } else {  // the band wraps through red (hue 0)
    cv::Mat upper;
    cv::inRange(hsv, cv::Scalar(options_.hue_from, low_sv[1], low_sv[2]), cv::Scalar(179, 255, 255),
                upper);
    cv::inRange(hsv, cv::Scalar(0, low_sv[1], low_sv[2]), cv::Scalar(options_.hue_to, 255, 255),
                mask);
    mask |= upper;
  }
  if (options_.morphology_radius_px > 0) {
    const int r = options_.morphology_radius_px;
    const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1});
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, disc);   // speckle
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, disc);  // specular highlights, pores
  }
  return mask;
}

std::vector<PeachDetection> ColorPeachDetector::detect(const cv::Mat& color) const {
  return detections_from_mask(foreground(color), options_.blobs);
}

}  // namespace handeye
