#include "detection.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "handeye/core/board_detection.hpp"

namespace handeye::server {
namespace {

// Camera-frame centre of a circle: the median of the valid cloud points within a third of the
// circle's radius of its projected centre (the cross at the centre is on the board plane too).
std::optional<Eigen::Vector3d> centre_point(const cv::Mat& cloud, const Eigen::Vector2d& center,
                                            double radius_px) {
  if (cloud.empty() || cloud.type() != CV_32FC3) return std::nullopt;
  const int r = std::max(1, static_cast<int>(radius_px / 3.0));
  std::vector<double> xs, ys, zs;
  const int cu = static_cast<int>(std::lround(center.x()));
  const int cv_ = static_cast<int>(std::lround(center.y()));
  for (int v = cv_ - r; v <= cv_ + r; ++v)
    for (int u = cu - r; u <= cu + r; ++u) {
      if (u < 0 || v < 0 || u >= cloud.cols || v >= cloud.rows) continue;
      const cv::Vec3f p = cloud.at<cv::Vec3f>(v, u);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]) || p[2] <= 0)
        continue;
      xs.push_back(p[0]);
      ys.push_back(p[1]);
      zs.push_back(p[2]);
    }
  if (xs.size() < 3) return std::nullopt;
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return Eigen::Vector3d(median(xs), median(ys), median(zs));
}

}  // namespace

FrameDetection detect_frame(const Frame& frame, const BoardSpec& board) {
  FrameDetection out;
  const BoardDetection detection = detect_board(frame.intensity, board, {}, &frame.camera);
  out.found = detection.found;
  out.error_code = detection.error_code;
  out.error = detection.error;
  nlohmann::json circles = nlohmann::json::array();
  cv::cvtColor(frame.intensity, out.overlay, cv::COLOR_GRAY2BGR);
  for (const DetectedCircle& c : detection.circles) {
    nlohmann::json item = {{"index", c.index},
                           {"center_px", {c.center_px.x(), c.center_px.y()}},
                           {"diameter_px", c.diameter_px}};
    if (detection.found) {
      if (auto p = centre_point(frame.cloud, c.center_px, c.diameter_px / 2.0)) {
        out.points.push_back({c.index, *p});
        item["camera_mm"] = {p->x(), p->y(), p->z()};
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
