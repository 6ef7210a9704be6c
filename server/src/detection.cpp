#include "detection.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/point_lookup.hpp"

namespace handeye::server {
FrameDetection detect_frame(const Frame& frame, const BoardSpec& board) {
  FrameDetection out;
  const BoardDetection detection = detect_board(frame.intensity, board, {}, &frame.camera);
  out.found = detection.found;
  out.error_code = detection.error_code;
  out.error = detection.error;
  nlohmann::json circles = nlohmann::json::array();
  cv::cvtColor(frame.intensity, out.overlay, cv::COLOR_GRAY2BGR);
  // The plane lookup averages hundreds of TOF samples instead of four (point_lookup.hpp).
  std::vector<PointLookup> lookups;
  if (detection.found)
    lookups = lookup_points(frame.cloud, frame.camera, detection, LookupMethod::plane);
  for (std::size_t i = 0; i < detection.circles.size(); ++i) {
    const DetectedCircle& c = detection.circles[i];
    nlohmann::json item = {{"index", c.index},
                           {"center_px", {c.center_px.x(), c.center_px.y()}},
                           {"diameter_px", c.diameter_px}};
    if (detection.found) {
      if (i < lookups.size() && lookups[i].point) {
        const Eigen::Vector3d& p = *lookups[i].point;
        out.points.push_back({c.index, p, lookups[i].covariance});
        item["camera_mm"] = {p.x(), p.y(), p.z()};
      } else if (i < lookups.size()) {
        item["lookup_error"] = lookups[i].error;
      }
    }
    circles.push_back(item);
    const cv::Point centre(static_cast<int>(std::lround(c.center_px.x())),
                           static_cast<int>(std::lround(c.center_px.y())));
    cv::circle(out.overlay, centre, static_cast<int>(c.diameter_px / 2.0), cv::Scalar(0, 200, 0),
               1);
    cv::drawMarker(out.overlay, centre, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 8, 1);
    cv::putText(out.overlay, std::to_string(c.index), centre + cv::Point(6, -6),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 128, 0), 1);
  }
  if (!detection.found)
    cv::putText(out.overlay, detection.error_code.empty() ? "not found" : detection.error_code,
                cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 255), 2);
  out.summary = {
      {"found", detection.found},           {"circles", circles},
      {"points", out.points.size()},        {"max_residual_px", detection.max_residual_px},
      {"spacing_px", detection.spacing_px}, {"candidates", detection.stats.candidates}};
  if (!detection.found) {
    out.summary["error_code"] = detection.error_code;
    out.summary["error"] = detection.error;
  }
  return out;
}

}  // namespace handeye::server
