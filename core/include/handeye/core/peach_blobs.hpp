#pragma once
// Foreground mask -> one detection per peach: connected regions, size filters, and the
// separation of touching peaches. Each distance-transform peak is a disc (centre, inscribed
// radius); a weaker peak is a peach of its own only when the region narrows to a neck between
// it and every stronger one (the saddle test below). Pixels then go to the disc whose rim is
// nearest (|p - c_i| - r_i smallest): for two overlapping discs that boundary runs through the
// points where their rims cross.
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
  // ...and it is farther than this many of its own inscribed radii from every stronger seed...
  double seed_min_separation = 0.9;
  // ...and every path from it to a stronger seed dips below this fraction of its own inscribed
  // radius (a neck). Two equal discs with centres D apart have a neck of sqrt(1 - (D/2r)²)·r,
  // so 0.75 separates them from D > 1.32 r on; a peach cut by a leaf (a flat ridge) stays one.
  double seed_max_saddle_ratio = 0.75;
  double min_seed_radius_px = 4.0;  // peaks thinner than this are leaf-cut slivers, not peaches
};

// `foreground` is CV_8UC1, nonzero where a peach pixel is. Score of each detection: the fraction
// of its minimum enclosing circle that it fills (1 for a fully visible round peach).
std::vector<PeachDetection> detections_from_mask(const cv::Mat& foreground,
                                                 const PeachBlobOptions& options);

}  // namespace handeye
