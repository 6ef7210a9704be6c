#pragma once
// SVG 1.1 of a board layout at true scale: width/height in mm, user units = mm.
#include <string>

#include "handeye/core/board_layout.hpp"

namespace handeye {

std::string board_svg(const BoardLayout& layout);

}  // namespace handeye
