#pragma once
// One frame -> the board's circle centres in the camera frame (mm), with the overlay image the
// API offers for download. Wraps the vision code of core/ (board_detection.hpp and the 2D->3D
// lookup).
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/frame.hpp"
#include "handeye/core/hand_eye_problem.hpp"

namespace handeye::server {

struct FrameDetection {
  bool found = false;
  std::string error_code, error;
  std::vector<CapturePoint> points;  // camera frame, mm, circles with a valid 3D centre
  nlohmann::json summary;            // what the API reports (pixels, counts, reason)
  cv::Mat overlay;                   // BGR: the intensity image with the detection drawn on it
};

FrameDetection detect_frame(const Frame& frame, const BoardSpec& board);

}  // namespace handeye::server
