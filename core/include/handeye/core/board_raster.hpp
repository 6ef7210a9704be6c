#pragma once
// A board layout rasterized at a given resolution (for PNG output): 8-bit grey, anti-aliased.
// Page millimetre x maps to pixel u = x·dpi/25.4 − 0.5 (pixel centres at integer coordinates).
#include <opencv2/core.hpp>

#include "handeye/core/board_layout.hpp"

namespace handeye {

// Throws std::invalid_argument naming `dpi` outside [10, 1200].
cv::Mat rasterize_board(const BoardLayout& layout, double dpi);

}  // namespace handeye
