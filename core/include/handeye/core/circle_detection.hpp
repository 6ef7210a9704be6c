#pragma once
// Circle-centre extraction of section 3.2 on an 8-bit amplitude or colour image: illumination
// normalization, Canny edge support, contours screened by area, convexity, roundness and
// hierarchy, then a least-squares ellipse fit on sub-pixel edge points. Finds every circle-like
// blob; which of them form the board is decided by circle_order.hpp.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "handeye/core/board.hpp"

namespace handeye {

struct CircleDetectionOptions {
  BoardPolarity polarity = BoardPolarity::dark_on_light;
  double min_area_px = 12.0;       // smaller blobs are noise or text
  double max_area_fraction = 0.2;  // of the image area
  double min_convexity = 0.88;     // blob area / convex hull area
  double min_axis_ratio = 0.3;     // minor / major axis; a circle tilted by 70° still passes
  double min_fill = 0.85;          // blob area / fitted ellipse area, lower and upper bound
  double max_fill = 1.15;
  double min_edge_support = 0.5;  // fraction of outline pixels on a Canny edge
  bool refine_edges = true;       // sub-pixel edge points instead of the pixel outline
  // Fill stats.sharpness and stats.dynamic_range (about a quarter of the detection time; the
  // board detection measures them only when it fails, for the diagnosis).
  bool image_quality = true;
};

struct CircleCandidate {
  Eigen::Vector2d center;  // ellipse centre, pixels
  double major_px = 0.0;   // full axis lengths
  double minor_px = 0.0;
  double angle_rad = 0.0;          // of the major axis, from +u toward +v
  double area_px = 0.0;            // π/4 · major · minor
  double edge_width_px = 0.0;      // mean 25 %–75 % transition length across the outline
  bool refined = false;            // sub-pixel edge fit succeeded (else the pixel outline fit)
  std::vector<cv::Point> contour;  // outer outline, pixels
};

struct CircleDetectionStats {
  int outer_contours = 0;  // outer blob outlines considered
  int border_blobs = 0;    // circle-like blobs cut by the image border (dropped)
  int candidates = 0;
  double sharpness = 0.0;      // strongest gradient / intensity range; about 0.4 / blur sigma
  double dynamic_range = 0.0;  // 99th − 1st percentile grey level
};

// 8-bit grey view of a CV_8UC1/3/4 image (colour converted from BGR). Throws
// std::invalid_argument naming `image` for any other type or an empty image.
cv::Mat to_gray8(const cv::Mat& image);

// stats.sharpness and stats.dynamic_range of an image, as detect_circles measures them.
void measure_image_quality(const cv::Mat& image, BoardPolarity polarity,
                           CircleDetectionStats& stats);

std::vector<CircleCandidate> detect_circles(const cv::Mat& image,
                                            const CircleDetectionOptions& options,
                                            CircleDetectionStats* stats = nullptr);

}  // namespace handeye
