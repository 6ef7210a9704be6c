#pragma once
// A learned detector on OpenCV DNN, loading an ONNX model by path (models/peach_detector.onnx is
// a small one trained by scripts/train_peach_model.py on rendered peach images).
//
// Model contract (docs/localization.md):
//   input   float32 N×3×H×W, N = 1, RGB (not BGR) scaled to [0, 1]; H×W = input_height ×
//           input_width below (the colour image is resized to it, aspect ignored).
//   output  either a MASK: float32 1×1×h×w, per-pixel peach probability in [0, 1] (h×w any
//           size, resized back to the image), thresholded at mask_threshold and then separated
//           into peaches like the colour detector's mask (peach_blobs.hpp);
//           or BOXES: float32 K×5 or 1×K×5, rows [x0, y0, x1, y1, score] with corners
//           normalized to [0, 1]; rows scoring >= box_threshold become detections whose mask is
//           the ellipse inscribed in the box.
// The layout is checked once at load time by running the model on a blank image.
#include <memory>
#include <string>

#include "handeye/core/peach_blobs.hpp"
#include "handeye/core/peach_detector.hpp"

namespace handeye {

struct DnnPeachDetectorOptions {
  std::string model_path;
  int input_width = 160;
  int input_height = 120;
  double mask_threshold = 0.5;
  double box_threshold = 0.5;
  PeachBlobOptions blobs;
};

class DnnPeachDetector final : public PeachDetector {
 public:
  // Loads and checks the model. Throws std::invalid_argument when the file is missing, is not a
  // loadable ONNX model, or its output has neither layout; the message names the path.
  explicit DnnPeachDetector(DnnPeachDetectorOptions options);
  ~DnnPeachDetector() override;
  std::string_view name() const override { return "dnn"; }
  std::vector<PeachDetection> detect(const cv::Mat& color) const override;
  // The model's peach probability resized to the image (CV_32FC1); empty for a box model.
  cv::Mat probability(const cv::Mat& color) const;

 private:
  struct Impl;
  DnnPeachDetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handeye
