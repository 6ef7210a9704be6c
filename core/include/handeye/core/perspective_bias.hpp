#pragma once
// Under perspective the image of a circle is an ellipse whose centre is not the image of the
// circle's centre (the near half looks larger). With the board homography and the printed
// diameters that offset is known exactly: the circle (x−c)ᵀ(x−c) = r² maps to the conic
// C' = H⁻ᵀ C H⁻¹, whose centre differs from H·c. This shifts every ellipse centre onto the
// projected circle centre, iterating the homography fit a few times.
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/camera_model.hpp"
#include "handeye/core/circle_order.hpp"

namespace handeye {

// Ellipse centre minus projected centre of a board circle under board_to_image (pinhole, no
// distortion), in the image units of H.
Eigen::Vector2d ellipse_center_offset(const Eigen::Matrix3d& board_to_image,
                                      const Eigen::Vector2d& center_mm, double radius_mm);

// Returns the corrected centres, index order. With a camera the homography is fitted in
// undistorted normalized coordinates and the result distorted back; without one the image is
// treated as a pinhole image.
std::vector<Eigen::Vector2d> correct_perspective_bias(const OrderedCircles& grid,
                                                      const BoardSpec& spec,
                                                      const CameraModel* camera);

}  // namespace handeye
