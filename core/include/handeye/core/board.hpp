#pragma once
// The circle calibration board of section 3.1: rows x cols circles on a regular grid, the
// upper-left (origin, index 0) circle larger, a cross in every circle for the TCP needle.
//
// Board frame: origin at the centre of circle 0, x along the first row toward index 1, y down
// the first column toward index `cols`, z = x × y, into the board (a camera that sees the
// printed side looks along +z). Circle k sits at row k / cols, column k % cols, at
// (column·spacing, row·spacing, 0). Lengths in millimetres.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace handeye {

enum class BoardPolarity { dark_on_light, light_on_dark };
std::string_view to_string(BoardPolarity polarity);  // "dark-on-light" | "light-on-dark"
std::optional<BoardPolarity> parse_board_polarity(std::string_view text);

enum class BoardCorner { upper_left, upper_right, lower_left, lower_right };
std::string_view to_string(BoardCorner corner);  // "upper_left", ...
std::optional<BoardCorner> parse_board_corner(std::string_view text);

struct BoardSpec {
  int rows = 4;
  int cols = 5;
  double spacing_mm = 50.0;
  double circle_diameter_mm = 25.0;
  double origin_diameter_mm = 40.0;
  bool cross = true;
  double cross_line_width_mm = 1.0;
  double margin_mm = 10.0;  // from the outermost circle edge to the board edge
  BoardPolarity polarity = BoardPolarity::dark_on_light;
  std::string page = "A4";

  int circle_count() const { return rows * cols; }
  // Centre of circle `index` in the board frame.
  Eigen::Vector3d circle_center(int index) const;
  double circle_diameter(int index) const {
    return index == 0 ? origin_diameter_mm : circle_diameter_mm;
  }
  int corner_index(BoardCorner corner) const;
  // The corner indices in the paper's touch order: upper left, upper right, lower left, lower
  // right (section 2.2, step 2).
  std::vector<int> corner_indices() const;
  // Board outline in the board frame: min corner (x, y) and max corner (x, y).
  Eigen::Vector2d extent_min() const;
  Eigen::Vector2d extent_max() const;

  // Empty when valid, otherwise one message per problem naming the field.
  std::vector<std::string> validate() const;
};

}  // namespace handeye
