#include "handeye/core/dnn_peach_detector.hpp"

#include <algorithm>
#include <filesystem>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace handeye {

struct DnnPeachDetector::Impl {
  mutable cv::dnn::Net net;  // forward() is not const in OpenCV
  bool mask_output = true;
};

namespace {

cv::Mat run(cv::dnn::Net& net, const cv::Mat& color, cv::Size input) {
  // RGB in [0, 1], N×3×H×W: the layout scripts/train_peach_model.py trains with.
  const cv::Mat blob =
      cv::dnn::blobFromImage(color, 1.0 / 255.0, input, cv::Scalar(), true, false, CV_32F);
  net.setInput(blob);
  return net.forward().clone();
}

// 1×1×h×w -> mask layout; K×5 or 1×K×5 -> box layout; anything else is not a peach model.
bool is_mask_layout(const cv::Mat& out) {
  return out.dims == 4 && out.size[0] == 1 && out.size[1] == 1;
}
bool is_box_layout(const cv::Mat& out) {
  return (out.dims == 2 && out.size[1] == 5) ||
         (out.dims == 3 && out.size[0] == 1 && out.size[2] == 5);
}

std::string shape_of(const cv::Mat& m) {
  std::string s;
  for (int i = 0; i < m.dims; ++i) s += (i ? "x" : "") + std::to_string(m.size[i]);
  return s;
}

}  // namespace

DnnPeachDetector::DnnPeachDetector(DnnPeachDetectorOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  const std::string& path = options_.model_path;
  if (path.empty()) throw std::invalid_argument("dnn detector: no model path given (--model)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument("dnn detector: model file '" + path + "' does not exist");
  if (options_.input_width < 8 || options_.input_height < 8)
    throw std::invalid_argument("dnn detector: input_width and input_height must be >= 8");
  try {
    impl_->net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("dnn detector: model file '" + path +
                                "' is not a loadable ONNX model: " + e.what());
  }
  if (impl_->net.empty())
    throw std::invalid_argument("dnn detector: model file '" + path + "' holds no network");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  cv::Mat out;
  try {
    out = run(impl_->net, cv::Mat::zeros(options_.input_height, options_.input_width, CV_8UC3),
              {options_.input_width, options_.input_height});
  } catch (const cv::Exception& e) {
    throw std::invalid_argument("dnn detector: model '" + path + "' does not run on a 1x3x" +
                                std::to_string(options_.input_height) + "x" +
                                std::to_string(options_.input_width) + " input: " + e.what());
  }
  if (is_mask_layout(out)) {
    impl_->mask_output = true;
  } else if (is_box_layout(out)) {
    impl_->mask_output = false;
  } else {
    throw std::invalid_argument("dnn detector: model '" + path + "' outputs " + shape_of(out) +
                                "; expected a 1x1xHxW mask or Kx5 boxes (docs/localization.md)");
  }
}

DnnPeachDetector::~DnnPeachDetector() = default;

cv::Mat DnnPeachDetector::probability(const cv::Mat& color) const {
  if (color.empty() || color.type() != CV_8UC3)
    throw std::invalid_argument("color image: expected a non-empty 8-bit BGR (CV_8UC3) image");
  if (!impl_->mask_output) return {};
  const cv::Mat out = run(impl_->net, color, {options_.input_width, options_.input_height});
  const cv::Mat plane(out.size[2], out.size[3], CV_32F, const_cast<float*>(out.ptr<float>()));
  cv::Mat full;
  cv::resize(plane, full, color.size(), 0, 0, cv::INTER_LINEAR);
  return full;
}

std::vector<PeachDetection> DnnPeachDetector::detect(const cv::Mat& color) const {
  if (impl_->mask_output) {
    const cv::Mat p = probability(color);
    auto detections = detections_from_mask(p > options_.mask_threshold, options_.blobs);
    // Upsampled from the model's grid, the edge is good to a model pixel, not an image pixel.
    const bool coarse = options_.input_width < color.cols || options_.input_height < color.rows;
    for (PeachDetection& d : detections) d.outline_pixel_accurate = !coarse;
    return detections;
  }
  if (color.empty() || color.type() != CV_8UC3)
    throw std::invalid_argument("color image: expected a non-empty 8-bit BGR (CV_8UC3) image");
  const cv::Mat out = run(impl_->net, color, {options_.input_width, options_.input_height});
  const int rows = out.dims == 2 ? out.size[0] : out.size[1];
  const float* data = out.ptr<float>();
  const cv::Rect image({0, 0}, color.size());
  std::vector<PeachDetection> detections;
  for (int k = 0; k < rows; ++k) {
    const float* row = data + 5 * k;
    if (!(row[4] >= options_.box_threshold)) continue;
    const cv::Rect box =
        cv::Rect(cv::Point(cvRound(row[0] * color.cols), cvRound(row[1] * color.rows)),
                 cv::Point(cvRound(row[2] * color.cols), cvRound(row[3] * color.rows))) &
        image;
    if (box.width < 4 || box.height < 4) continue;
    PeachDetection d;
    d.box = box;
    d.mask = cv::Mat::zeros(box.size(), CV_8UC1);
    cv::ellipse(d.mask, cv::Point(box.width / 2, box.height / 2),
                cv::Size(box.width / 2, box.height / 2), 0, 0, 360, cv::Scalar(255), cv::FILLED);
    d.score = std::clamp(static_cast<double>(row[4]), 0.0, 1.0);
    d.outline_pixel_accurate = false;  // an ellipse inscribed in a box, not an outline
    d.truncated = box.x == 0 || box.y == 0 || box.br().x == color.cols || box.br().y == color.rows;
    detections.push_back(std::move(d));
  }
  std::stable_sort(
      detections.begin(), detections.end(),
      [](const PeachDetection& a, const PeachDetection& b) { return a.score > b.score; });
  return detections;
}

}  // namespace handeye
