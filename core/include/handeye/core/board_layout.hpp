#pragma once
// The printable page of a BoardSpec as a list of primitives in page millimetres (origin at the
// page's top-left corner, x right, y down, the printed side facing the viewer). The SVG, PDF and
// PNG writers only translate these primitives, so all three show the same true-scale board.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "handeye/core/board.hpp"

namespace handeye {

enum class Ink { dark, light };

struct PageSize {
  double width_mm = 210.0;
  double height_mm = 297.0;
};

// "A3", "A4", "A5", "Letter", "Legal" (case-insensitive) or "<w>x<h>mm", e.g. "300x200mm".
// Throws std::invalid_argument naming the `page` field when the text is none of these.
PageSize parse_page_size(const std::string& page);

struct DrawnCircle {
  int index = 0;  // board index k, -1 for decoration
  Eigen::Vector2d center_mm;
  double diameter_mm = 0.0;
  Ink ink = Ink::dark;
};

struct DrawnLine {
  Eigen::Vector2d from_mm, to_mm;
  double width_mm = 0.0;
  Ink ink = Ink::dark;
};

struct DrawnText {
  Eigen::Vector2d baseline_left_mm;  // start of the baseline
  double height_mm = 0.0;            // font size (em height)
  std::string text;
  Ink ink = Ink::dark;
};

struct BoardLayout {
  BoardSpec spec;
  PageSize page;                     // oriented as printed (landscape when it fits better)
  Eigen::Vector2d board_origin_mm;   // page position of circle 0's centre (board frame origin)
  Ink background = Ink::light;       // page colour
  std::vector<DrawnCircle> circles;  // board circles, index order
  std::vector<DrawnLine> lines;      // crosses and ruler ticks
  std::vector<DrawnText> texts;      // index numbers and ruler labels
  double ruler_length_mm = 0.0;      // 0 when the page has no room for a ruler
};

// Lays the board out centred on its page with the crosses of section 3.1 (point 4), an index
// number beside every circle and a ruler with millimetre ticks to check the print scale.
// Throws std::invalid_argument naming the field when the spec is invalid or does not fit the page.
BoardLayout layout_board(const BoardSpec& spec);

}  // namespace handeye
