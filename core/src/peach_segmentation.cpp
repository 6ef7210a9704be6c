#include "handeye/core/peach_segmentation.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace handeye {

PeachSegment segment_peach(const cv::Mat& cloud, const PeachDetection& detection, double fx,
                           const PeachSegmentationOptions& options) {
  if (cloud.empty() || cloud.type() != CV_32FC3)
    throw std::invalid_argument("frame.cloud: expected an organized CV_32FC3 cloud in mm");
  if ((detection.box & cv::Rect({0, 0}, cloud.size())) != detection.box ||
      detection.mask.size() != detection.box.size() || detection.mask.type() != CV_8UC1)
    throw std::invalid_argument("detection: box outside the cloud or mask of another size/type");

  cv::Mat mask = detection.mask;  // shares the caller's pixels: erode into a new buffer
  if (options.mask_erosion_px > 0) {
    mask = cv::Mat();
    const int r = options.mask_erosion_px;
    cv::erode(detection.mask, mask,
              cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}), {-1, -1}, 1,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    // A small or thin mask would vanish: then keep it whole rather than lose the peach.
    if (cv::countNonZero(mask) < options.min_cluster_points) mask = detection.mask;
  }

  PeachSegment segment;
  std::vector<cv::Point> pixels;
  const cv::Mat roi = cloud(detection.box);
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    const cv::Vec3f* p = roi.ptr<cv::Vec3f>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (m[x] && std::isfinite(p[x][0]) && std::isfinite(p[x][1]) && std::isfinite(p[x][2]) &&
          p[x][2] > 0.0f)
        pixels.emplace_back(x, y);
  }
  segment.valid_points = static_cast<int>(pixels.size());
  if (segment.valid_points < options.min_cluster_points) return segment;

  // A regular pixel grid keeps the cost bounded: stride s keeps every s-th row and column.
  int stride = 1;
  while (static_cast<double>(pixels.size()) / (stride * stride) > options.max_points) ++stride;
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  points->reserve(pixels.size() / (stride * stride) + 1);
  std::vector<float> depths;
  std::vector<cv::Point> cells;  // each point's pixel on the stride grid
  for (const cv::Point& px : pixels) {
    if (px.x % stride || px.y % stride) continue;
    const cv::Vec3f& p = roi.at<cv::Vec3f>(px);
    points->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    cells.emplace_back(px.x / stride, px.y / stride);
    depths.push_back(p[2]);
  }

  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> outliers;
  outliers.setInputCloud(points);
  outliers.setMeanK(options.outlier_neighbours);
  outliers.setStddevMulThresh(options.outlier_stddev);
  pcl::Indices kept;
  outliers.filter(kept);
  segment.inlier_points = static_cast<int>(kept.size());
  if (segment.inlier_points < options.min_cluster_points) return segment;

  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const double spacing = depths[depths.size() / 2] / std::max(fx, 1.0) * stride;
  // The depth scatter of neighbouring pixels of the mask at the sampling stride.
  std::vector<float> steps;
  for (int y = 0; y < mask.rows; y += stride) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    const cv::Vec3f* p = roi.ptr<cv::Vec3f>(y);
    for (int x = 0; x + stride < mask.cols; x += stride)
      if (m[x] && m[x + stride] && std::isfinite(p[x][2]) && std::isfinite(p[x + stride][2]))
        steps.push_back(std::abs(p[x][2] - p[x + stride][2]));
  }
  double scatter = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    scatter = 1.4826 * steps[steps.size() / 2];
  }
  const double tolerance =
      std::max({options.cluster_tolerance_mm, options.cluster_tolerance_pixels * spacing,
                options.cluster_tolerance_noise_sigmas * scatter});
  // Euclidean clustering on the organized grid: points are linked when their pixels are within
  // two grid cells (bridging a dropped or removed pixel) and their points within `tolerance`.
  // A surface is connected through its neighbouring pixels, so this finds the clusters a k-d
  // tree would at a fraction of the cost (the tolerance grows with the noise, and a tree's
  // radius searches with it).
  const cv::Size grid((mask.cols + stride - 1) / stride, (mask.rows + stride - 1) / stride);
  cv::Mat index(grid, CV_32S, cv::Scalar(-1));
  for (std::size_t k = 0; k < kept.size(); ++k) index.at<int>(cells[kept[k]]) = kept[k];
  cv::Mat label(grid, CV_32S, cv::Scalar(-1));
  const float tolerance2 = static_cast<float>(tolerance * tolerance);
  std::vector<std::vector<int>> groups;
  std::vector<cv::Point> stack;
  for (int k : kept) {
    if (label.at<int>(cells[k]) >= 0) continue;
    const int id = static_cast<int>(groups.size());
    groups.emplace_back();
    label.at<int>(cells[k]) = id;
    stack.assign(1, cells[k]);
    while (!stack.empty()) {
      const cv::Point c = stack.back();
      stack.pop_back();
      const int a = index.at<int>(c);
      groups[id].push_back(a);
      const Eigen::Vector3f pa = (*points)[a].getVector3fMap();
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const cv::Point n(c.x + dx, c.y + dy);
          if (n.x < 0 || n.y < 0 || n.x >= grid.width || n.y >= grid.height) continue;
          const int b = index.at<int>(n);
          if (b < 0 || label.at<int>(n) >= 0) continue;
          if (((*points)[b].getVector3fMap() - pa).squaredNorm() > tolerance2) continue;
          label.at<int>(n) = id;
          stack.push_back(n);
        }
    }
  }
  for (const std::vector<int>& g : groups) {
    if (static_cast<int>(g.size()) < options.min_cluster_points) continue;
    std::vector<Eigen::Vector3f> cluster;
    cluster.reserve(g.size());
    for (int i : g) cluster.push_back((*points)[i].getVector3fMap());
    segment.clusters.push_back(std::move(cluster));
  }
  std::stable_sort(segment.clusters.begin(), segment.clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return segment;
}

}  // namespace handeye
