#pragma once
// Detection mask -> the peach's surface points (section 4.3, step 3, "segment the peach point
// cloud"): mask pixels of the organized cloud, invalid points removed, statistical outlier
// removal (PCL), Euclidean clustering on the organized grid (points linked within two pixels and
// the tolerance below). Clusters are returned largest first: the largest is the
// peach; another large one means the mask held two peaches at different depths (or a peach and
// a leaf), which the caller reports instead of merging.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "handeye/core/peach_detector.hpp"

namespace handeye {

struct PeachSegmentationOptions {
  // Mask pixels this close to the mask's edge are dropped: TOF pixels on a silhouette mix the
  // peach with what is behind it ("flying pixels").
  int mask_erosion_px = 2;
  int outlier_neighbours = 16;  // statistical outlier removal: k of the mean distance
  double outlier_stddev = 2.0;  // ...and the threshold in standard deviations
  // Euclidean clustering tolerance: the larger of this and `cluster_tolerance_pixels` times the
  // point spacing at the detection's median depth (z / fx).
  double cluster_tolerance_mm = 4.0;
  double cluster_tolerance_pixels = 3.0;
  // ...and of this many times the measured depth scatter between horizontally adjacent mask
  // pixels (1.4826 · median |z(u+1) - z(u)|): TOF range noise grows with distance and falling
  // return (several mm at 1 m), and a tolerance below it breaks one peach into random pieces.
  double cluster_tolerance_noise_sigmas = 2.5;
  int min_cluster_points = 30;
  // Above this many valid points the mask is subsampled on a regular pixel grid first (keeps the
  // cost bounded for peaches close to the camera; a sphere fit needs far fewer).
  int max_points = 4000;
};

struct PeachSegment {
  int valid_points = 0;   // mask pixels with a finite point, before filtering
  int inlier_points = 0;  // after statistical outlier removal
  // Euclidean clusters, largest first, camera frame, mm.
  std::vector<std::vector<Eigen::Vector3f>> clusters;
};

// `cloud` is the frame's organized CV_32FC3 cloud (mm, NaN invalid) of the colour image's size.
// Throws std::invalid_argument when its type or size does not match the detection.
PeachSegment segment_peach(const cv::Mat& cloud, const PeachDetection& detection, double fx,
                           const PeachSegmentationOptions& options);

}  // namespace handeye
