#pragma once
// Section 4.3: detect peaches in the colour image, segment each one's points, fit a sphere, and
// carry the centre camera -> end (the active calibration, camera_to_end) -> base (the robot pose
// at capture, end_to_base). Never throws on bad input: problems are error diagnostics naming
// the field, and success = false.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "handeye/core/diagnostic.hpp"
#include "handeye/core/frame.hpp"
#include "handeye/core/peach_detector.hpp"
#include "handeye/core/peach_segmentation.hpp"
#include "handeye/core/sphere_fit.hpp"

namespace handeye {

struct PeachLocalizationOptions {
  PeachSegmentationOptions segmentation;
  SphereFitOptions sphere;
  // A peach whose visible mask covers less than this fraction of its fitted sphere's silhouette
  // is flagged occluded (leaves in front, a neighbour, the image border).
  double occluded_below_visible_fraction = 0.85;
  // A second cluster of a detection with at least this fraction of the first's points is fitted
  // as a peach of its own (two peaches at different depths in one mask) and flagged.
  double second_cluster_min_fraction = 0.3;
  // Refine on the silhouette cone (sphere_fit.hpp) from the mask's true silhouette edge: the
  // edge pixels beyond which, 2 and 3 pixels outward, lies something farther than the whole
  // peach (|c| + r) or no return. Edges against a leaf, a neighbour or the image border are not
  // the peach's outline and are left out. Used when the kept edge spans at least this arc
  // around the peach (a short arc does not fix a cone) with at least this many pixels, and
  // only on detections whose outline is pixel-accurate (PeachDetection::outline_pixel_accurate).
  bool use_silhouette = true;
  double silhouette_min_arc_deg = 120.0;
  int silhouette_min_edge_pixels = 24;
};

struct LocalizedPeach {
  int id = 0;  // 1-based, in order of decreasing score
  cv::Rect box;
  double score = 0.0;  // detector score
  int points = 0;      // surface points used for the fit (the cluster)
  // Sphere centre: the peach's centre, where a grasp closes.
  Eigen::Vector3d center_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d center_end = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> center_base;  // empty without a robot pose
  // Mean of the visible surface points: the paper's "center of mass". On a one-sided view it
  // sits about half a radius in front of the true centre, toward the camera.
  Eigen::Vector3d centroid_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid_end = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> centroid_base;
  double radius = 0.0;            // mm
  double fit_rms = 0.0;           // mm, surface distances of the fit's inliers
  double visible_fraction = 0.0;  // visible mask pixels / pixels of the fitted sphere's disc
  // The fit used the image silhouette (enough of the outline visible against the background):
  // centre on the silhouette cone's axis, radius from its half-angle, distance from the depth
  // points (sphere_fit.hpp). Else the free sphere fit on the depth points alone.
  bool silhouette_fit = false;
  bool occluded = false;
  // Every reason for doubt, as stable codes: "occluded", "split" (separated from a touching
  // neighbour in the image), "depth_split" (separated from another cluster of its mask),
  // "merged_fragments" (several detections were one peach cut by a leaf), "truncated" (image
  // border), "radius_at_bound".
  std::vector<std::string> flags;
  // Where to grasp: the sphere centre, approached along the camera's line of sight (unit vector
  // from the camera's optical centre toward the centre); both in the end frame and, with a
  // pose, in the base frame.
  Eigen::Vector3d approach_end = Eigen::Vector3d::UnitZ();
  std::optional<Eigen::Vector3d> approach_base;
};

struct PeachLocalization {
  bool success = false;
  std::vector<LocalizedPeach> peaches;
  int detections = 0;                   // what the detector returned, before the 3D stages
  std::vector<Diagnostic> diagnostics;  // errors (success = false) and per-peach warnings
};

// `camera_to_end` is the active hand-eye calibration (translation in mm); empty gives the
// "no_calibration" error. `end_to_base` is the robot pose at capture (mm); empty leaves the
// base-frame fields empty. The frame needs `color` and either `cloud` or `depth` (a cloud is
// built from depth and `camera` when it is empty).
PeachLocalization localize_peaches(const Frame& frame, const PeachDetector& detector,
                                   const std::optional<Eigen::Isometry3d>& camera_to_end,
                                   const std::optional<Eigen::Isometry3d>& end_to_base,
                                   const PeachLocalizationOptions& options = {});

// The colour image with each peach's box, id, fitted silhouette and flags drawn (CV_8UC3 BGR).
cv::Mat draw_localization_overlay(const cv::Mat& color, const PeachLocalization& localization,
                                  const CameraModel& camera);

}  // namespace handeye
