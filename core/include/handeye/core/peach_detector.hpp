#pragma once
// Peach detection in the colour image (section 4.3, step 3): the paper used a HALCON network;
// here the detector is pluggable (ColorPeachDetector by default, DnnPeachDetector for an ONNX
// model). A detector only looks at pixels; the 3D stages (peach_segmentation.hpp,
// sphere_fit.hpp) turn each detection into a centre.
#include <opencv2/core.hpp>
#include <string_view>
#include <vector>

namespace handeye {

struct PeachDetection {
  cv::Rect box;        // pixels of the colour image (registered to the depth image)
  cv::Mat mask;        // CV_8UC1 of box.size(): 255 where the pixel shows this peach
  double score = 0.0;  // [0, 1], the detector's confidence (its meaning: see each detector)
  // This blob was one connected region holding several peaches and was separated (distance
  // transform peaks, peach_blobs.hpp). Its mask is a part of a region, not a whole silhouette.
  bool split = false;
  bool truncated = false;  // the mask touches the image border: part of the peach is outside
  // The mask's edge is the peach's outline to about a pixel (a colour threshold at full
  // resolution). False for a mask upsampled from a coarser model output: then the localization
  // does not fit the silhouette cone to it (peach_localization.hpp) and uses the depth alone.
  bool outline_pixel_accurate = true;
};

class PeachDetector {
 public:
  virtual ~PeachDetector() = default;
  virtual std::string_view name() const = 0;
  // `color` is CV_8UC3 BGR. Throws std::invalid_argument naming the problem when it is empty or
  // of another type.
  virtual std::vector<PeachDetection> detect(const cv::Mat& color) const = 0;
};

}  // namespace handeye
