#pragma once
// The whole of section 3.2 for one image: circle candidates, ordering, verification and the
// perspective correction of the centres; on failure a reason a person can act on (how many
// circles were found and the likely cause).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/camera_model.hpp"
#include "handeye/core/circle_detection.hpp"

namespace handeye {

struct DetectedCircle {
  int index = 0;
  Eigen::Vector2d center_px;          // projected circle centre (perspective-corrected)
  Eigen::Vector2d ellipse_center_px;  // centre of the fitted ellipse
  double diameter_px = 0.0;           // mean of the ellipse axes
  double major_px = 0.0, minor_px = 0.0, angle_rad = 0.0;
  std::vector<cv::Point> contour;
};

struct BoardDetectionOptions {
  bool correct_perspective = true;
  CircleDetectionOptions circles;  // polarity is taken from the board spec
};

struct BoardDetection {
  BoardSpec spec;  // the board that was looked for
  bool found = false;
  std::string error_code;  // circle_order.hpp codes, plus "board_cut_off", "board_too_small",
                           // "too_dark", "too_blurred"
  std::string error;
  std::vector<DetectedCircle> circles;                           // index order when found
  Eigen::Matrix3d board_to_image = Eigen::Matrix3d::Identity();  // board mm -> pixel
  double max_residual_px = 0.0;
  double spacing_px = 0.0;
  CircleDetectionStats stats;
};

BoardDetection detect_board(const cv::Mat& image, const BoardSpec& spec,
                            const BoardDetectionOptions& options = {},
                            const CameraModel* camera = nullptr);

}  // namespace handeye
