#include "handeye/core/board_detection.hpp"

#include <algorithm>
#include <cstdio>

#include "handeye/core/circle_order.hpp"
#include "handeye/core/perspective_bias.hpp"

namespace handeye {
namespace {

// The likely cause when too few circles were found, most specific first.
void diagnose(BoardDetection& d, const std::vector<CircleCandidate>& cand, const BoardSpec& spec) {
  const int n = spec.circle_count();
  const int found = static_cast<int>(cand.size());
  char head[160];
  std::snprintf(head, sizeof head, "board not found: %d of %d circles (%d x %d) found", found, n,
                spec.rows, spec.cols);
  double median_d = 0.0;
  if (!cand.empty()) {
    std::vector<double> ds;
    for (const auto& c : cand) ds.push_back(0.5 * (c.major_px + c.minor_px));
    std::nth_element(ds.begin(), ds.begin() + ds.size() / 2, ds.end());
    median_d = ds[ds.size() / 2];
  }
  const CircleDetectionStats& s = d.stats;
  char why[320];
  if (s.dynamic_range < 30) {
    d.error_code = "too_dark";
    std::snprintf(why, sizeof why,
                  "the image is too dark or flat (grey range %.0f levels); add light or exposure",
                  s.dynamic_range);
  } else if (s.sharpness < 0.1) {
    d.error_code = "too_blurred";
    std::snprintf(why, sizeof why,
                  "the image is too blurred (sharpness %.2f, about %.1f px blur); refocus or hold "
                  "still",
                  s.sharpness, s.sharpness > 0 ? 0.4 / s.sharpness : 99.0);
  } else if (s.border_blobs > 0 && found + s.border_blobs >= n / 2) {
    d.error_code = "board_cut_off";
    std::snprintf(why, sizeof why,
                  "the board is partly outside the image (%d circles cut by the image border)",
                  s.border_blobs);
  } else if (found > 0 && median_d < 6.0) {
    d.error_code = "board_too_small";
    std::snprintf(why, sizeof why,
                  "the board is too small in the image (circles about %.1f px across); move closer",
                  median_d);
  } else {
    d.error_code = "too_few_circles";
    std::snprintf(why, sizeof why,
                  "circles are hidden, outside the image, or the board spec does not match");
  }
  d.error = std::string(head) + "; " + why;
}

}  // namespace

BoardDetection detect_board(const cv::Mat& image, const BoardSpec& spec,
                            const BoardDetectionOptions& options, const CameraModel* camera) {
  BoardDetection d;
  d.spec = spec;
  CircleDetectionOptions copt = options.circles;
  copt.polarity = spec.polarity;
  copt.image_quality = false;  // measured below only when it is needed for the diagnosis
  const std::vector<CircleCandidate> cand = detect_circles(image, copt, &d.stats);
  if (static_cast<int>(cand.size()) < spec.circle_count()) {
    measure_image_quality(image, spec.polarity, d.stats);
    diagnose(d, cand, spec);
    return d;
  }
  const OrderResult order = order_circles(cand, spec);
  if (!order.ok) {
    d.error_code = order.error_code;
    char head[160];
    std::snprintf(head, sizeof head,
                  "board not found (%zu circle-like blobs, board has %d): ", cand.size(),
                  spec.circle_count());
    d.error = head + order.error;
    return d;
  }
  const OrderedCircles& g = order.grid;
  std::vector<Eigen::Vector2d> centers;
  if (options.correct_perspective) {
    centers = correct_perspective_bias(g, spec, camera);
  } else {
    for (const auto& c : g.circles) centers.push_back(c.center);
  }
  for (int k = 0; k < spec.circle_count(); ++k) {
    const CircleCandidate& c = g.circles[k];
    d.circles.push_back({k, centers[k], c.center, 0.5 * (c.major_px + c.minor_px), c.major_px,
                         c.minor_px, c.angle_rad, c.contour});
  }
  d.board_to_image = g.board_to_image;
  d.max_residual_px = g.max_residual_px;
  d.spacing_px = g.spacing_px;
  d.found = true;
  return d;
}

}  // namespace handeye
