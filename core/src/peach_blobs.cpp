#include "handeye/core/peach_blobs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace handeye {
namespace {

struct Seed {
  cv::Point at;
  float radius;  // distance-transform value: the inscribed radius there
};

// Distance-transform peaks that each stand for one peach: local maxima, strong enough, not
// another pixel of a stronger peak's plateau, and separated from every stronger peak by a neck.
std::vector<Seed> find_seeds(const cv::Mat& distance, const PeachBlobOptions& options) {
  double max_value = 0.0;
  cv::minMaxLoc(distance, nullptr, &max_value);
  const float floor_value = static_cast<float>(
      std::max(options.min_seed_radius_px, options.seed_min_relative_radius * max_value));
  cv::Mat dilated;
  cv::dilate(distance, dilated, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<Seed> candidates;
  for (int y = 0; y < distance.rows; ++y) {
    const float* d = distance.ptr<float>(y);
    const float* m = dilated.ptr<float>(y);
    for (int x = 0; x < distance.cols; ++x)
      if (d[x] >= floor_value && d[x] >= m[x]) candidates.push_back({{x, y}, d[x]});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Seed& a, const Seed& b) { return a.radius > b.radius; });
  std::vector<Seed> seeds;
  cv::Mat labels;
  for (const Seed& c : candidates) {
    const bool separate = std::all_of(seeds.begin(), seeds.end(), [&](const Seed& s) {
      const double dx = c.at.x - s.at.x, dy = c.at.y - s.at.y;
      return std::sqrt(dx * dx + dy * dy) > options.seed_min_separation * s.radius;
    });
    if (!separate) continue;
    if (!seeds.empty()) {
      // Connected to a stronger seed through pixels at least this deep inside: the same peach
      // (a ridge, a plateau), not a neighbour behind a neck.
      const cv::Mat high = distance >= options.seed_max_saddle_ratio * c.radius;
      cv::connectedComponents(high, labels, 8, CV_32S);
      const int own = labels.at<int>(c.at);
      const bool joined = std::any_of(seeds.begin(), seeds.end(),
                                      [&](const Seed& s) { return labels.at<int>(s.at) == own; });
      if (joined) continue;
    }
    seeds.push_back(c);
  }
  return seeds;
}

PeachDetection make_detection(const cv::Mat& part, cv::Point roi_origin, cv::Size image,
                              bool split) {
  const cv::Rect local = cv::boundingRect(part);
  PeachDetection detection;
  detection.box = local + roi_origin;
  detection.mask = part(local).clone();
  detection.split = split;
  detection.truncated = detection.box.x == 0 || detection.box.y == 0 ||
                        detection.box.br().x == image.width || detection.box.br().y == image.height;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(detection.mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> outline;
  for (const auto& c : contours) outline.insert(outline.end(), c.begin(), c.end());
  cv::Point2f centre;
  float radius = 0.0f;
  cv::minEnclosingCircle(outline, centre, radius);
  const double area = cv::countNonZero(detection.mask);
  const double circle = std::numbers::pi * std::max(1.0, static_cast<double>(radius * radius));
  detection.score = std::clamp(area / circle, 0.0, 1.0);
  return detection;
}

}  // namespace

std::vector<PeachDetection> detections_from_mask(const cv::Mat& foreground,
                                                 const PeachBlobOptions& options) {
  if (foreground.empty() || foreground.type() != CV_8UC1)
    throw std::invalid_argument("foreground mask: expected a non-empty CV_8UC1 image");
  const cv::Size image = foreground.size();
  const double max_area = options.max_area_fraction * image.area();
  cv::Mat labels, stats, centroids;
  const int count =
      cv::connectedComponentsWithStats(foreground != 0, labels, stats, centroids, 8, CV_32S);
  std::vector<PeachDetection> detections;
  for (int label = 1; label < count; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options.min_area_px || area > max_area) continue;
    // The region's box with a 2-pixel background margin, so the distance transform sees the
    // region's true edge.
    const cv::Rect tight(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    const cv::Rect padded = tight - cv::Point(2, 2) + cv::Size(4, 4);
    cv::Mat region = cv::Mat::zeros(padded.size(), CV_8UC1);
    const cv::Rect inside = padded & cv::Rect({0, 0}, image);
    cv::Mat(labels(inside) == label).copyTo(region(inside - padded.tl()));

    cv::Mat distance;
    cv::distanceTransform(region, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    const std::vector<Seed> seeds = find_seeds(distance, options);
    if (seeds.size() <= 1) {
      detections.push_back(make_detection(region, padded.tl(), image, false));
      continue;
    }
    // Each pixel to the seed disc whose rim is nearest (signed distance |p - c| - r).
    cv::Mat owner(region.size(), CV_32S, cv::Scalar(-1));
    for (int y = 0; y < region.rows; ++y) {
      const std::uint8_t* in = region.ptr<std::uint8_t>(y);
      int* o = owner.ptr<int>(y);
      for (int x = 0; x < region.cols; ++x) {
        if (!in[x]) continue;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < seeds.size(); ++i) {
          const double dx = x - seeds[i].at.x, dy = y - seeds[i].at.y;
          const double rim = std::sqrt(dx * dx + dy * dy) - seeds[i].radius;
          if (rim < best) {
            best = rim;
            o[x] = static_cast<int>(i);
          }
        }
      }
    }
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const cv::Mat part = owner == static_cast<int>(i);
      if (cv::countNonZero(part) < options.min_area_px) continue;
      detections.push_back(make_detection(part, padded.tl(), image, true));
    }
  }
  std::stable_sort(
      detections.begin(), detections.end(),
      [](const PeachDetection& a, const PeachDetection& b) { return a.score > b.score; });
  return detections;
}

}  // namespace handeye
