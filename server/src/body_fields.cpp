#include "body_fields.hpp"

#include <cmath>

#include "handeye/api/json_text.hpp"

namespace handeye::server {
namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string names(const std::set<std::string>& known) {
  std::string out;
  for (const auto& k : known) out += (out.empty() ? "" : ", ") + k;
  return out;
}

}  // namespace

std::string describe(const Json& value) {
  return api::describe_type(value);
}

void require_object(const Json& body, const std::set<std::string>& known, const std::string& path) {
  if (!body.is_object())
    throw ApiError(400, "invalid_type", "expected an object, got " + describe(body),
                   path.empty() ? "(body)" : path, "send a JSON object");
  for (auto it = body.begin(); it != body.end(); ++it)
    if (!known.count(it.key()))
      throw ApiError(400, "unknown_field", "unknown field '" + it.key() + "'", join(path, it.key()),
                     "known fields: " + names(known));
}

std::optional<std::string> optional_string(const Json& body, const std::string& key,
                                           const std::string& path) {
  auto it = body.find(key);
  if (it == body.end() || it->is_null()) return std::nullopt;
  if (!it->is_string())
    throw ApiError(400, "invalid_type", "expected a string, got " + describe(*it), join(path, key),
                   "send a JSON string");
  return it->get<std::string>();
}

std::string required_string(const Json& body, const std::string& key, const std::string& path) {
  std::optional<std::string> value = optional_string(body, key, path);
  if (!value)
    throw ApiError(400, "missing_field", "the field is required", join(path, key),
                   "add \"" + key + "\" (a string)");
  return *value;
}

std::optional<int> optional_int(const Json& body, const std::string& key, const std::string& path) {
  auto it = body.find(key);
  if (it == body.end() || it->is_null()) return std::nullopt;
  if (!it->is_number_integer() && !it->is_number_unsigned())
    throw ApiError(400, "invalid_type", "expected an integer, got " + describe(*it),
                   join(path, key), "send a whole number");
  const long long v = it->get<long long>();
  if (v < -1000000000 || v > 1000000000)
    throw ApiError(422, "out_of_range", "the integer is out of range", join(path, key),
                   "send a small whole number");
  return static_cast<int>(v);
}

std::optional<double> optional_positive(const Json& body, const std::string& key,
                                        const std::string& path) {
  auto it = body.find(key);
  if (it == body.end() || it->is_null()) return std::nullopt;
  if (!it->is_number())
    throw ApiError(400, "invalid_type", "expected a number, got " + describe(*it), join(path, key),
                   "send a number greater than 0");
  const double v = it->get<double>();
  if (!std::isfinite(v) || !(v > 0.0))
    throw ApiError(422, "out_of_range", "must be a finite number greater than 0", join(path, key),
                   "send a standard error in the calibration's length unit, e.g. 0.3");
  return v;
}

std::optional<bool> optional_bool(const Json& body, const std::string& key,
                                  const std::string& path) {
  auto it = body.find(key);
  if (it == body.end() || it->is_null()) return std::nullopt;
  if (!it->is_boolean())
    throw ApiError(400, "invalid_type", "expected true or false, got " + describe(*it),
                   join(path, key), "send a JSON boolean");
  return it->get<bool>();
}

std::vector<double> numbers_at(const Json& value, std::size_t size, const std::string& field) {
  if (!value.is_array())
    throw ApiError(400, "invalid_type", "expected an array of numbers, got " + describe(value),
                   field, "send [x, y, z, ...] as numbers");
  if (size > 0 && value.size() != size)
    throw ApiError(
        422, "invalid_size",
        "expected " + std::to_string(size) + " numbers, got " + std::to_string(value.size()), field,
        "send exactly " + std::to_string(size) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item = field + "[" + std::to_string(i) + "]";
    if (!value[i].is_number())
      throw ApiError(400, "invalid_type", "expected a number, got " + describe(value[i]), item,
                     "NaN and Infinity are not allowed; send a finite number");
    const double v = value[i].get<double>();
    if (!std::isfinite(v))
      throw ApiError(422, "non_finite", "the number is not finite", item, "send a finite number");
    out.push_back(v);
  }
  return out;
}

std::optional<std::vector<double>> optional_numbers(const Json& body, const std::string& key,
                                                    std::size_t size, const std::string& path) {
  auto it = body.find(key);
  if (it == body.end() || it->is_null()) return std::nullopt;
  return numbers_at(*it, size, join(path, key));
}

}  // namespace handeye::server
