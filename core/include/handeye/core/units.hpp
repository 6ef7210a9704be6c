#pragma once
// Length and angle units declared once per document. Inside the core every length is in
// millimetres and every angle in radians; documents convert at their edge.
#include <optional>
#include <string_view>

namespace handeye {

enum class LengthUnit { millimetre, metre };
enum class AngleUnit { degree, radian };

struct Units {
  LengthUnit length = LengthUnit::millimetre;
  AngleUnit angle = AngleUnit::degree;
};

// Millimetres per one `unit`.
double millimetres_per(LengthUnit unit);
// Radians per one `unit`.
double radians_per(AngleUnit unit);

std::string_view to_string(LengthUnit unit);  // "mm" | "m"
std::string_view to_string(AngleUnit unit);   // "deg" | "rad"
std::optional<LengthUnit> parse_length_unit(std::string_view text);
std::optional<AngleUnit> parse_angle_unit(std::string_view text);

}  // namespace handeye
