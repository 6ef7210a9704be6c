#include "handeye/core/board.hpp"

#include <algorithm>
#include <cmath>

namespace handeye {

std::string_view to_string(BoardPolarity polarity) {
  return polarity == BoardPolarity::dark_on_light ? "dark-on-light" : "light-on-dark";
}

std::optional<BoardPolarity> parse_board_polarity(std::string_view text) {
  if (text == "dark-on-light") return BoardPolarity::dark_on_light;
  if (text == "light-on-dark") return BoardPolarity::light_on_dark;
  return std::nullopt;
}

std::string_view to_string(BoardCorner corner) {
  switch (corner) {
    case BoardCorner::upper_left:
      return "upper_left";
    case BoardCorner::upper_right:
      return "upper_right";
    case BoardCorner::lower_left:
      return "lower_left";
    case BoardCorner::lower_right:
      return "lower_right";
  }
  return "?";
}

std::optional<BoardCorner> parse_board_corner(std::string_view text) {
  for (BoardCorner c : {BoardCorner::upper_left, BoardCorner::upper_right, BoardCorner::lower_left,
                        BoardCorner::lower_right})
    if (to_string(c) == text) return c;
  return std::nullopt;
}

Eigen::Vector3d BoardSpec::circle_center(int index) const {
  return {(index % cols) * spacing_mm, (index / cols) * spacing_mm, 0.0};
}

int BoardSpec::corner_index(BoardCorner corner) const {
  switch (corner) {
    case BoardCorner::upper_left:
      return 0;
    case BoardCorner::upper_right:
      return cols - 1;
    case BoardCorner::lower_left:
      return (rows - 1) * cols;
    case BoardCorner::lower_right:
      return rows * cols - 1;
  }
  return 0;
}

std::vector<int> BoardSpec::corner_indices() const {
  return {corner_index(BoardCorner::upper_left), corner_index(BoardCorner::upper_right),
          corner_index(BoardCorner::lower_left), corner_index(BoardCorner::lower_right)};
}

Eigen::Vector2d BoardSpec::extent_min() const {
  const double r = std::max(origin_diameter_mm, circle_diameter_mm) / 2.0 + margin_mm;
  return {-r, -r};
}

Eigen::Vector2d BoardSpec::extent_max() const {
  const double r = std::max(origin_diameter_mm, circle_diameter_mm) / 2.0 + margin_mm;
  return {(cols - 1) * spacing_mm + r, (rows - 1) * spacing_mm + r};
}

std::vector<std::string> BoardSpec::validate() const {
  std::vector<std::string> errors;
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (rows < 2) errors.push_back("rows: must be at least 2");
  if (cols < 2) errors.push_back("cols: must be at least 2");
  if (rows > 64 || cols > 64) errors.push_back("rows/cols: at most 64 each");
  if (!finite_positive(spacing_mm)) errors.push_back("spacing_mm: must be a positive number");
  if (!finite_positive(circle_diameter_mm))
    errors.push_back("circle_diameter_mm: must be a positive number");
  if (!finite_positive(origin_diameter_mm))
    errors.push_back("origin_diameter_mm: must be a positive number");
  if (!(std::isfinite(margin_mm) && margin_mm >= 0.0))
    errors.push_back("margin_mm: must be zero or positive");
  if (!(std::isfinite(cross_line_width_mm) && cross_line_width_mm > 0.0))
    errors.push_back("cross_line_width_mm: must be a positive number");
  if (errors.empty()) {
    // The origin must stand out (section 3.1, point 1) and no two circles may touch.
    if (origin_diameter_mm < 1.25 * circle_diameter_mm)
      errors.push_back(
          "origin_diameter_mm: must be at least 1.25 x circle_diameter_mm so the origin circle "
          "is clearly the largest in every view");
    if ((origin_diameter_mm + circle_diameter_mm) / 2.0 >= 0.9 * spacing_mm)
      errors.push_back("spacing_mm: too small, neighbouring circles (origin included) would touch");
    if (cross && cross_line_width_mm >= circle_diameter_mm / 4.0)
      errors.push_back("cross_line_width_mm: must be below a quarter of circle_diameter_mm");
  }
  return errors;
}

}  // namespace handeye
