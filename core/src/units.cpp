#include "handeye/core/units.hpp"

#include <numbers>

namespace handeye {

double millimetres_per(LengthUnit unit) {
  return unit == LengthUnit::metre ? 1000.0 : 1.0;
}

double radians_per(AngleUnit unit) {
  return unit == AngleUnit::degree ? std::numbers::pi / 180.0 : 1.0;
}

std::string_view to_string(LengthUnit unit) {
  return unit == LengthUnit::metre ? "m" : "mm";
}
std::string_view to_string(AngleUnit unit) {
  return unit == AngleUnit::degree ? "deg" : "rad";
}

std::optional<LengthUnit> parse_length_unit(std::string_view text) {
  if (text == "mm") return LengthUnit::millimetre;
  if (text == "m") return LengthUnit::metre;
  return std::nullopt;
}

std::optional<AngleUnit> parse_angle_unit(std::string_view text) {
  if (text == "deg") return AngleUnit::degree;
  if (text == "rad") return AngleUnit::radian;
  return std::nullopt;
}

}  // namespace handeye
