#pragma once
// The TOF range calibration (core/range_calibration.hpp) as a JSON file, for the daemon's
// devices.camera.range_calibration option (config/README.md):
//   {"range_calibration": 1, "range_min_mm": 500, "range_max_mm": 936,
//    "range_coefficients": [...], "amplitude_min": 19.3, "amplitude_max": 220.4,
//    "amplitude_values": [...], "amplitude_reference_mm": 500, "amplitude_falloff_exponent": 1}
// range_coefficients: the cubic B-spline's control values (segments + 3) over the range span;
// amplitude_values: g at equally spaced knots over the amplitude span, the last one 0.
#include <nlohmann/json.hpp>
#include <string>

#include "handeye/core/range_calibration.hpp"

namespace handeye::server {

nlohmann::json range_calibration_to_json(const RangeCalibration& calibration);
// Throws std::invalid_argument naming `field` and the member when the document is malformed.
RangeCalibration range_calibration_from_json(const nlohmann::json& document,
                                             const std::string& field);
// Reads and parses the file; throws std::invalid_argument naming `field` and the path.
RangeCalibration read_range_calibration_file(const std::string& path, const std::string& field);

}  // namespace handeye::server
