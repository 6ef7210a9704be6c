#pragma once
// Ordering of section 3.2: the paper's vector-angle and centroid method made robust to
// perspective, lens distortion and clutter.
//
// 1. Origin: the circle that is clearly larger than its neighbours (section 3.1, point 1),
//    compared locally so perspective cannot make a near small circle win.
// 2. Its two nearest same-size neighbours; the cross product of formula (5) decides which is X:
//    with p_k the centre of index k (u right, v down), (p_1 − p_0) × (p_cols − p_0) > 0 for a
//    board seen from its printed side.
//    Pairs among the four nearest are tried nearest first (a diagonal neighbour can be nearer
//    under strong perspective); the first growing into a complete grid wins.
// 3. The grid grows cell by cell, each centre predicted by a homography (board cell -> image)
//    fitted to the nearby centres assigned so far, so converging and curved rows are followed.
// 4. Checks: the grid has exactly rows x cols circles, the centroid lies between the X and Y
//    directions (formula 5), and a board-plane -> image homography fitted to all ordered
//    centres reprojects every one of them within a fraction of the spacing.
// A mirrored view (board seen through from behind) of a non-square grid is told apart by its
// row length and rejected; of a square grid it cannot be told apart (see docs/vision.md).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/core/board.hpp"
#include "handeye/core/circle_detection.hpp"

namespace handeye {

struct OrderedCircles {
  std::vector<CircleCandidate> circles;  // index k = row·cols + column
  Eigen::Matrix3d board_to_image;        // homography: board (x, y, 1) in mm -> pixel
  double max_residual_px = 0.0;          // of that homography over all centres
  double spacing_px = 0.0;               // median neighbour distance in the image
};

struct OrderResult {
  bool ok = false;
  std::string error_code;  // "too_few_circles", "origin_not_found", "ambiguous_origin",
                           // "grid_mismatch", "mirrored", "grid_incomplete", "ambiguous_grid",
                           // "order_inconsistent"
  std::string error;       // plain language
  OrderedCircles grid;
};

OrderResult order_circles(const std::vector<CircleCandidate>& candidates, const BoardSpec& spec);

// (a × b) of formula (5) in pixel coordinates.
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace handeye
