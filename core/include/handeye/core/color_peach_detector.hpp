#pragma once
// The default detector: peach skin by colour. Ripe peaches are red through orange-yellow and
// saturated; leaves are green, branches and soil are dull. HSV thresholds, then an opening and
// a closing, then peach_blobs.hpp (size filters, watershed separation).
#include "handeye/core/peach_blobs.hpp"
#include "handeye/core/peach_detector.hpp"

namespace handeye {

struct ColorPeachDetectorOptions {
  // OpenCV's HSV scale: hue in [0, 180), saturation and value in [0, 255]. Peach hue wraps
  // through red: a pixel is skin when hue >= hue_from or hue <= hue_to.
  int hue_from = 160;
  int hue_to = 28;
  int saturation_min = 100;  // peach skin ~200; grey-brown bark, wood, walls ~50
  int value_min = 35;        // low: the shaded side of a peach is dark but still peach
  int morphology_radius_px = 2;
  PeachBlobOptions blobs;
};

class ColorPeachDetector final : public PeachDetector {
 public:
  // Throws std::invalid_argument naming the option when one is out of range.
  explicit ColorPeachDetector(ColorPeachDetectorOptions options = {});
  std::string_view name() const override { return "color"; }
  std::vector<PeachDetection> detect(const cv::Mat& color) const override;
  // The thresholded, cleaned foreground mask (CV_8UC1), for overlays and tuning.
  cv::Mat foreground(const cv::Mat& color) const;

 private:
  ColorPeachDetectorOptions options_;
};

}  // namespace handeye
