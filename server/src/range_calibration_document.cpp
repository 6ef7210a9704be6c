#include "range_calibration_document.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "json_file.hpp"

namespace handeye::server {

namespace {

using nlohmann::json;

double number_at(const json& d, const char* key, const std::string& field) {
  const auto it = d.find(key);
  if (it == d.end() || !it->is_number() || !std::isfinite(it->get<double>()))
    throw std::invalid_argument(field + "." + key + ": must be a finite number");
  return it->get<double>();
}

std::vector<double> numbers_at(const json& d, const char* key, const std::string& field) {
  const auto it = d.find(key);
  if (it == d.end() || !it->is_array())
    throw std::invalid_argument(field + "." + key + ": must be an array of numbers");
  std::vector<double> out;
  for (const json& v : *it) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw std::invalid_argument(field + "." + key + ": every value must be a finite number");
    out.push_back(v.get<double>());
  }
  return out;
}

}  // namespace

json range_calibration_to_json(const RangeCalibration& c) {
  return {{"range_calibration", 1},
          {"range_min_mm", c.range_min_mm()},
          {"range_max_mm", c.range_max_mm()},
          {"range_coefficients", c.range_coefficients()},
          {"amplitude_min", c.amplitude_min()},
          {"amplitude_max", c.amplitude_max()},
          {"amplitude_values", c.amplitude_values()},
          {"amplitude_reference_mm", c.amplitude_reference_mm()},
          {"amplitude_falloff_exponent", c.amplitude_falloff_exponent()}};
}

RangeCalibration range_calibration_from_json(const json& d, const std::string& field) {
  if (!d.is_object()) throw std::invalid_argument(field + ": must be a JSON object");
  // Checked by type first: json::value() would throw its own type_error for a string.
  const auto version = d.find("range_calibration");
  if (version == d.end() || !version->is_number_integer() || version->get<long long>() != 1)
    throw std::invalid_argument(field + ".range_calibration: must be 1 (the format version)");
  try {
    return RangeCalibration(
        number_at(d, "range_min_mm", field), number_at(d, "range_max_mm", field),
        numbers_at(d, "range_coefficients", field), number_at(d, "amplitude_min", field),
        number_at(d, "amplitude_max", field), numbers_at(d, "amplitude_values", field),
        number_at(d, "amplitude_reference_mm", field),
        number_at(d, "amplitude_falloff_exponent", field));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    // The model's own checks name its fields: put them under this document's field.
    if (what.rfind(field, 0) == 0) throw;
    throw std::invalid_argument(field + ": " + what);
  }
}

RangeCalibration read_range_calibration_file(const std::string& path, const std::string& field) {
  json document;
  try {
    document = read_json_file(path);
  } catch (const JsonFileError& e) {
    throw std::invalid_argument(field + ": " + e.what());
  }
  return range_calibration_from_json(document, field + " ('" + path + "')");
}

}  // namespace handeye::server
