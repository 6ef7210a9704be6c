#include "handeye/core/peach_localization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "handeye/core/depth_cloud.hpp"

namespace handeye {
namespace {

// One sphere candidate before frames and ids: what was fitted, from which detections' pixels.
struct Candidate {
  SphereFit fit;
  std::vector<Eigen::Vector3f> points;
  std::vector<int> detections;  // indices into the detector's output
  cv::Mat mask;                 // CV_8UC1 of the image: the pixels that show this peach
  cv::Rect box;
  double score = 0.0;
  bool depth_split = false;
  bool merged = false;
  bool silhouette = false;
};

Diagnostic error(std::string code, std::string message, std::string field) {
  return {Severity::error, std::move(code), std::move(message), std::move(field)};
}
Diagnostic warning(std::string code, std::string message, std::string field = "") {
  return {Severity::warning, std::move(code), std::move(message), std::move(field)};
}

std::string describe(const cv::Rect& box) {
  return "[" + std::to_string(box.x) + ", " + std::to_string(box.y) + ", " +
         std::to_string(box.width) + ", " + std::to_string(box.height) + "]";
}

Eigen::Vector3d centroid_of(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : points) sum += p.cast<double>();
  return points.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(points.size()));
}

// The fitted sphere's silhouette in the image: the projection of its rim, the circle where the
// rays from the optical centre graze it (polygon of 96 projected rim points, distortion
// included), in pixels; it may extend beyond the image.
std::vector<cv::Point> silhouette_polygon(const Eigen::Vector3d& c, double r,
                                          const CameraModel& camera) {
  const double d2 = c.squaredNorm() - r * r;
  if (!(d2 > 0.0) || c.z() <= 0.0) return {};
  const double d = c.norm();
  const Eigen::Vector3d axis = c / d;
  const Eigen::Vector3d rim_centre = axis * (d2 / d);
  const double rim_radius = r * std::sqrt(d2) / d;
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  std::vector<cv::Point> polygon;
  for (int k = 0; k < 96; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 96;
    const Eigen::Vector3d p = rim_centre + rim_radius * (std::cos(a) * e1 + std::sin(a) * e2);
    const auto px = camera.project(p);
    if (!px) return {};
    polygon.emplace_back(cvRound(px->x()), cvRound(px->y()));
  }
  return polygon;
}

// Fraction of the fitted sphere's silhouette (inside the image or not) that the candidate's
// pixels cover.
double visible_fraction(const Candidate& c, const CameraModel& camera) {
  std::vector<cv::Point> polygon = silhouette_polygon(c.fit.center, c.fit.radius, camera);
  if (polygon.empty()) return 0.0;
  const cv::Rect extent = cv::boundingRect(polygon);
  for (cv::Point& p : polygon) p -= extent.tl();
  cv::Mat silhouette = cv::Mat::zeros(extent.size() + cv::Size(1, 1), CV_8UC1);
  cv::fillPoly(silhouette, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
  const cv::Rect window(extent.tl(), silhouette.size());
  const cv::Rect overlap = window & cv::Rect({0, 0}, c.mask.size());
  cv::Mat covered = cv::Mat::zeros(silhouette.size(), CV_8UC1);
  if (!overlap.empty()) c.mask(overlap).copyTo(covered(overlap - window.tl()));
  // The masks lose a pixel or two of rim (shading, thresholds, antialiasing): forgive them.
  cv::dilate(covered, covered, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  const int total = cv::countNonZero(silhouette);
  const int seen = cv::countNonZero(silhouette & covered);
  return total > 0 ? static_cast<double>(seen) / total : 0.0;
}

// Rays of the candidate's true silhouette edge (PeachLocalizationOptions::use_silhouette): edge
// pixels whose outward probes, 2 and 3 pixels away from the fitted sphere's projected centre,
// are off the mask and show something behind the whole peach (range > |c| + r) or no return.
// A boundary pixel's centre lies half a pixel inside the true edge, so each ray goes through a
// point pushed half a pixel outward. `arc_deg` receives the angle the kept edge spans.
std::vector<Eigen::Vector3d> silhouette_rays(const Candidate& c, const cv::Mat& cloud,
                                             const CameraModel& camera, double& arc_deg) {
  arc_deg = 0.0;
  const auto centre_px = camera.project(c.fit.center);
  if (!centre_px) return {};
  const cv::Mat roi_mask = c.mask(c.box);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(roi_mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const double behind = c.fit.center.norm() + c.fit.radius;
  const cv::Rect image({0, 0}, cloud.size());
  auto background = [&](const cv::Point& q) {
    if (!image.contains(q) || c.mask.at<std::uint8_t>(q)) return false;
    const cv::Vec3f& p = cloud.at<cv::Vec3f>(q);
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) return true;
    return std::sqrt(p.dot(p)) > behind;
  };
  constexpr int kBins = 36;
  bool bins[kBins] = {};
  std::vector<Eigen::Vector3d> rays;
  for (const auto& contour : contours)
    for (const cv::Point& local : contour) {
      const Eigen::Vector2d q(local.x + c.box.x, local.y + c.box.y);
      const Eigen::Vector2d offset = q - *centre_px;
      if (offset.norm() < 1.0) continue;
      const Eigen::Vector2d out = offset.normalized();
      bool edge = true;
      for (double k : {2.0, 3.0}) {
        const Eigen::Vector2d probe = q + k * out;
        edge = edge && background(cv::Point(cvRound(probe.x()), cvRound(probe.y())));
      }
      if (!edge) continue;
      rays.push_back(camera.ray(q + 0.5 * out).normalized());
      const double angle = std::atan2(out.y(), out.x());  // (-pi, pi]
      const int bin = std::clamp(
          static_cast<int>((angle + std::numbers::pi) / (2.0 * std::numbers::pi) * kBins), 0,
          kBins - 1);
      bins[bin] = true;
    }
  arc_deg = 360.0 / kBins * std::count(std::begin(bins), std::end(bins), true);
  return rays;
}

// The detection's pixels for each of its candidates: a pixel goes to the sphere whose surface
// its point is nearest (pixels without a valid point to none).
void assign_pixels(const PeachDetection& d, const cv::Mat& cloud,
                   std::vector<Candidate*>& candidates) {
  for (Candidate* c : candidates) c->mask = cv::Mat::zeros(cloud.size(), CV_8UC1);
  if (candidates.size() == 1) {
    d.mask.copyTo(candidates[0]->mask(d.box));
    return;
  }
  for (int y = 0; y < d.mask.rows; ++y)
    for (int x = 0; x < d.mask.cols; ++x) {
      if (!d.mask.at<std::uint8_t>(y, x)) continue;
      const cv::Point at(x + d.box.x, y + d.box.y);
      const cv::Vec3f& v = cloud.at<cv::Vec3f>(at);
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]))) continue;
      const Eigen::Vector3d p(v[0], v[1], v[2]);
      Candidate* best = nullptr;
      double best_distance = std::numeric_limits<double>::infinity();
      for (Candidate* c : candidates) {
        const double distance = std::abs((p - c->fit.center).norm() - c->fit.radius);
        if (distance < best_distance) {
          best_distance = distance;
          best = c;
        }
      }
      best->mask.at<std::uint8_t>(at) = 255;
    }
}

}  // namespace

PeachLocalization localize_peaches(const Frame& frame, const PeachDetector& detector,
                                   const std::optional<Eigen::Isometry3d>& camera_to_end,
                                   const std::optional<Eigen::Isometry3d>& end_to_base,
                                   const PeachLocalizationOptions& options) {
  PeachLocalization out;
  auto& diags = out.diagnostics;
  if (!camera_to_end) {
    diags.push_back(error("no_calibration",
                          "no hand-eye calibration is active: solve one, then activate it with "
                          "POST /v1/calibrations/{id}/activate (offline: pass --hand-eye "
                          "RESULT.json)",
                          "calibration"));
  } else if (!camera_to_end->matrix().allFinite()) {
    diags.push_back(error("non_finite", "camera_to_end has non-finite entries", "camera_to_end"));
  }
  if (end_to_base && !end_to_base->matrix().allFinite())
    diags.push_back(error("non_finite", "the robot pose has non-finite entries", "pose"));
  if (frame.color.empty() || frame.color.type() != CV_8UC3)
    diags.push_back(error("invalid_image",
                          "the frame has no 8-bit BGR colour image; peaches are "
                          "detected by colour",
                          "color"));
  if (!(frame.camera.fx > 0.0 && frame.camera.fy > 0.0))
    diags.push_back(error("invalid_intrinsics", "fx and fy must be positive", "camera"));
  cv::Mat cloud = frame.cloud;
  if (!has_error(diags) && cloud.empty()) {
    try {
      cloud = organized_cloud_from_depth(frame.depth, frame.camera);
    } catch (const std::exception& e) {
      diags.push_back(error("invalid_depth",
                            std::string("no point cloud and no usable depth image: ") + e.what(),
                            "depth"));
    }
  }
  if (!has_error(diags) && (cloud.type() != CV_32FC3 || cloud.size() != frame.color.size()))
    diags.push_back(error("size_mismatch",
                          "the point cloud must be CV_32FC3 of the colour image's size (" +
                              std::to_string(frame.color.cols) + "x" +
                              std::to_string(frame.color.rows) + "), registered pixel to pixel",
                          "cloud"));
  if (has_error(diags)) return out;

  std::vector<PeachDetection> detections;
  try {
    detections = detector.detect(frame.color);
  } catch (const std::exception& e) {
    diags.push_back(error("detector_failed", e.what(), "detector"));
    return out;
  }
  out.detections = static_cast<int>(detections.size());

  // Each detection's clusters: the largest is its peach; another one nearly as large is a second
  // peach at another depth that the image could not separate.
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const PeachSegment segment =
        segment_peach(cloud, detections[i], frame.camera.fx, options.segmentation);
    if (segment.clusters.empty()) {
      diags.push_back(warning("too_few_points",
                              "detection " + describe(detections[i].box) + " has " +
                                  std::to_string(segment.valid_points) +
                                  " valid depth points: not located",
                              "detections"));
      continue;
    }
    const std::size_t first = segment.clusters.front().size();
    const std::size_t detection_start = candidates.size();
    for (std::size_t k = 0; k < segment.clusters.size(); ++k) {
      if (k > 0 && segment.clusters[k].size() < options.second_cluster_min_fraction * first) break;
      Candidate c;
      c.fit = fit_sphere(segment.clusters[k], options.sphere);
      if (!c.fit.success) {
        diags.push_back(warning("fit_failed",
                                "detection " + describe(detections[i].box) + ": " + c.fit.failure,
                                "detections"));
        continue;
      }
      c.points = segment.clusters[k];
      c.detections = {static_cast<int>(i)};
      c.box = detections[i].box;
      c.score = detections[i].score;
      c.depth_split =
          segment.clusters.size() > 1 && k == 0
              ? segment.clusters[1].size() >= options.second_cluster_min_fraction * first
              : k > 0;
      candidates.push_back(std::move(c));
    }
    std::vector<Candidate*> own;
    for (std::size_t k = detection_start; k < candidates.size(); ++k) own.push_back(&candidates[k]);
    if (!own.empty()) assign_pixels(detections[i], cloud, own);
  }

  // Two real peaches cannot be closer than the sum of their radii; two spheres much closer than
  // that (fits of fragments are loose), or masks just apart in the image, that one sphere
  // explains are fragments of one peach a leaf cut in two. Merge them and fit the union.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < candidates.size() && !merged; ++a)
      for (std::size_t b = a + 1; b < candidates.size() && !merged; ++b) {
        const double gap = (candidates[a].fit.center - candidates[b].fit.center).norm();
        // A fragment's own fit can be far off (half a noisy cap), so masks that fit together
        // in one peach's outline (the union of their boxes at most 1.25 times the longer side
        // of the larger) are tried too. Clusters of one mask (a depth split) are different
        // depths by construction.
        const cv::Rect& ba = candidates[a].box;
        const cv::Rect& bb = candidates[b].box;
        const cv::Rect both = ba | bb;
        const int side = std::max({ba.width, ba.height, bb.width, bb.height});
        const bool near_in_image = std::max(both.width, both.height) <= 1.25 * side;
        if (candidates[a].detections == candidates[b].detections) continue;
        if (gap >= 0.75 * (candidates[a].fit.radius + candidates[b].fit.radius) && !near_in_image)
          continue;
        Candidate u = candidates[a];
        u.points.insert(u.points.end(), candidates[b].points.begin(), candidates[b].points.end());
        u.fit = fit_sphere(u.points, options.sphere);
        // One sphere must explain both fragments, else they are two peaches after all.
        if (!u.fit.success || u.fit.inliers < 0.9 * static_cast<double>(u.points.size())) continue;
        u.detections.insert(u.detections.end(), candidates[b].detections.begin(),
                            candidates[b].detections.end());
        u.box |= candidates[b].box;
        u.mask |= candidates[b].mask;
        u.score = std::max(candidates[a].score, candidates[b].score);
        u.depth_split = candidates[a].depth_split || candidates[b].depth_split;
        u.merged = true;
        candidates[a] = std::move(u);
        candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(b));
        merged = true;
      }
  }
  // Where enough of the outline shows against the background, the silhouette fixes direction
  // and apparent size, the depth only the distance (sphere_fit.hpp, SilhouetteCone).
  // Every fit on the range residuals first (TOF errors lie along the rays): the outline-less
  // peaches keep it, and the others start the outline test from it.
  for (Candidate& c : candidates) c.fit = refine_sphere_along_rays(c.points, c.fit, options.sphere);
  if (options.use_silhouette)
    for (Candidate& c : candidates) {
      const bool accurate = std::all_of(c.detections.begin(), c.detections.end(), [&](int i) {
        return detections[i].outline_pixel_accurate;
      });
      if (!accurate) continue;
      double arc_deg = 0.0;
      const auto rays = silhouette_rays(c, cloud, frame.camera, arc_deg);
      if (static_cast<int>(rays.size()) < options.silhouette_min_edge_pixels ||
          arc_deg < options.silhouette_min_arc_deg)
        continue;
      const auto cone = fit_silhouette_cone(rays);
      if (!cone) continue;
      const SphereFit refined =
          refine_sphere_on_cone(c.points, *cone, c.fit.center.norm(), options.sphere);
      // The depth must agree with the silhouette's sphere. Not compared with the free fit: at 1 m
      // and more the range noise is large against the radius and the free fit drifts first.
      if (!refined.success || refined.inliers < 0.5 * static_cast<double>(c.points.size()))
        continue;
      c.fit = refined;
      c.silhouette = true;
    }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });

  const Eigen::Isometry3d& to_end = *camera_to_end;
  for (const Candidate& c : candidates) {
    LocalizedPeach p;
    p.id = static_cast<int>(out.peaches.size()) + 1;
    p.box = c.box;
    p.score = c.score;
    p.points = static_cast<int>(c.points.size());
    p.center_camera = c.fit.center;
    p.centroid_camera = centroid_of(c.points);
    p.radius = c.fit.radius;
    p.fit_rms = c.fit.rms_mm;
    p.center_end = to_end * p.center_camera;
    p.centroid_end = to_end * p.centroid_camera;
    p.approach_end = to_end.linear() * p.center_camera.normalized();
    if (end_to_base) {
      p.center_base = *end_to_base * p.center_end;
      p.centroid_base = *end_to_base * p.centroid_end;
      p.approach_base = end_to_base->linear() * p.approach_end;
    }
    p.visible_fraction = visible_fraction(c, frame.camera);
    p.occluded = p.visible_fraction < options.occluded_below_visible_fraction;
    p.silhouette_fit = c.silhouette;
    bool split = false, truncated = false;
    for (int i : c.detections) {
      split = split || detections[i].split;
      truncated = truncated || detections[i].truncated;
    }
    if (p.occluded) p.flags.push_back("occluded");
    if (split) p.flags.push_back("split");
    if (c.depth_split) p.flags.push_back("depth_split");
    if (c.merged) p.flags.push_back("merged_fragments");
    if (truncated) p.flags.push_back("truncated");
    if (c.fit.radius_at_bound) p.flags.push_back("radius_at_bound");
    out.peaches.push_back(std::move(p));
  }
  if (out.peaches.empty())
    diags.push_back(warning("no_peaches", "no peach located (" + std::to_string(out.detections) +
                                              " detections in the colour image)"));
  out.success = true;
  return out;
}

cv::Mat draw_localization_overlay(const cv::Mat& color, const PeachLocalization& localization,
                                  const CameraModel& camera) {
  cv::Mat overlay;
  if (color.type() == CV_8UC3) {
    overlay = color.clone();
  } else if (color.type() == CV_8UC1) {
    cv::cvtColor(color, overlay, cv::COLOR_GRAY2BGR);
  } else {
    overlay = cv::Mat::zeros(camera.height, camera.width, CV_8UC3);
  }
  for (const LocalizedPeach& p : localization.peaches) {
    const cv::Scalar colour = p.flags.empty() ? cv::Scalar(60, 220, 60) : cv::Scalar(0, 165, 255);
    cv::rectangle(overlay, p.box, colour, 2);
    const auto rim = silhouette_polygon(p.center_camera, p.radius, camera);
    if (!rim.empty()) cv::polylines(overlay, rim, true, cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
    if (const auto c = camera.project(p.center_camera)) {
      cv::drawMarker(overlay, cv::Point(cvRound(c->x()), cvRound(c->y())), cv::Scalar(255, 255, 0),
                     cv::MARKER_CROSS, 10, 1);
    }
    std::string label = std::to_string(p.id);
    for (const std::string& f : p.flags) label += " " + f;
    const cv::Point at(p.box.x, std::max(12, p.box.y - 4));
    cv::putText(overlay, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(overlay, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
  }
  return overlay;
}

}  // namespace handeye
