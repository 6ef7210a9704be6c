#pragma once
// Foreground mask -> one detection per peach: connected regions, size filters, and the
// separation of touching or overlapping peaches (distance transform peaks as watershed seeds).
// Shared by the colour and the DNN detectors, which differ only in how they make the mask.
#include <opencv2/core.hpp>
#include <vector>

#include "handeye/core/peach_detector.hpp"

namespace handeye {

struct PeachBlobOptions {
  double min_area_px = 120.0;      // smaller regions are noise or a peach too far away to locate
  double max_area_fraction = 0.5;  // of the image; larger regions are not one peach cluster
  // A distance-transform peak seeds its own peach when its value is at least this fraction of
  // the region's highest peak...
  double seed_min_relative_radius = 0.45;
  // ...and it is farther than this many of its own inscribed radii from every stronger seed.
  double seed_min_separation = 0.9;
  double min_seed_radius_px = 4.0;  // peaks thinner than this are leaf-cut slivers, not peaches
};

// `foreground` is CV_8UC1, nonzero where a peach pixel is. Score of each detection: the fraction
// of its minimum enclosing circle that it fills (1 for a fully visible round peach).
std::vector<PeachDetection> detections_from_mask(const cv::Mat& foreground,
                                                 const PeachBlobOptions& options);

}  // namespace handeye
