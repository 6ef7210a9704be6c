#include "handeye/core/peach_segmentation.hpp"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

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
  for (const cv::Point& px : pixels) {
    if (px.x % stride || px.y % stride) continue;
    const cv::Vec3f& p = roi.at<cv::Vec3f>(px);
    points->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
    depths.push_back(p[2]);
  }

  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> outliers;
  outliers.setInputCloud(points);
  outliers.setMeanK(options.outlier_neighbours);
  outliers.setStddevMulThresh(options.outlier_stddev);
  auto inliers = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  outliers.filter(*inliers);
  segment.inlier_points = static_cast<int>(inliers->size());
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
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(inliers);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(options.min_cluster_points);
  extraction.setMaxClusterSize(std::numeric_limits<int>::max());
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(inliers);
  extraction.extract(clusters);  // sorted largest first
  for (const pcl::PointIndices& c : clusters) {
    std::vector<Eigen::Vector3f> cluster;
    cluster.reserve(c.indices.size());
    for (int i : c.indices) cluster.push_back((*inliers)[i].getVector3fMap());
    segment.clusters.push_back(std::move(cluster));
  }
  std::stable_sort(segment.clusters.begin(), segment.clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return segment;
}

}  // namespace handeye
