#include "document_reader.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "document_writer.hpp"

namespace handeye::api::detail {

std::string member_path(const std::string& object_path, std::string_view key) {
  return object_path.empty() ? std::string(key) : object_path + "." + std::string(key);
}

std::string element_path(const std::string& array_path, std::size_t index) {
  return array_path + "[" + std::to_string(index) + "]";
}

std::string FieldPath::spell() const {
  if (parent_ == nullptr) return std::string(text_);
  if (element_ != 0) return element_path(parent_->spell(), element_ - 1);
  return member_path(parent_->spell(), key_);
}

std::string quoted_list(std::initializer_list<std::string_view> names) {
  std::string text;
  for (std::string_view n : names) {
    if (!text.empty()) text += ", ";
    text.append("\"").append(n).append("\"");  // append: GCC 12 -Wrestrict false positive
  }
  return text;
}

void DocumentReader::error(std::string field, std::string message) {
  errors_.push_back({std::move(field), std::move(message)});
}

std::optional<double> DocumentReader::statistic(const Json& value, const std::string& path) {
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  return number(value, path);
}

std::optional<Eigen::Vector3d> DocumentReader::statistic_vector(const Json& value,
                                                                const std::string& path) {
  if (array(value, path) == nullptr) return std::nullopt;
  if (value.size() != 3) {
    error(path, "expected 3 numbers, got " + std::to_string(value.size()));
    return std::nullopt;
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const std::optional<double> x = statistic(value[i], element_path(path, i));
    if (!x) return std::nullopt;
    v[i] = *x;
  }
  return v;
}

void DocumentReader::statistic_member(const Json& object, const std::string& path,
                                      std::string_view key, double& target) {
  if (const Json* v = optional(object, key)) {
    if (std::optional<double> x = statistic(*v, member_path(path, key))) target = *x;
  }
}

Json vector_to_json(const Eigen::Vector3d& v) {
  return tree([&](TreeWriter& w) { write_vector(w, v); });
}

Json stat_to_json(double x) {
  return tree([&](TreeWriter& w) { write_stat(w, x); });
}

Json stat_vector_to_json(const Eigen::Vector3d& v) {
  return tree([&](TreeWriter& w) { write_stat_vector(w, v); });
}

Json units_to_json(const Units& units) {
  return tree([&](TreeWriter& w) { write_units(w, units); });
}

}  // namespace handeye::api::detail
