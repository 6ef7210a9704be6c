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

bool DocumentReader::object(const Json& value, const std::string& path,
                            std::initializer_list<std::string_view> known) {
  if (!value.is_object()) {
    error(path, "expected an object, got " + describe_type(value));
    return false;
  }
  for (auto it = value.begin(); it != value.end(); ++it) {
    bool is_known = false;
    for (std::string_view k : known) is_known = is_known || it.key() == k;
    if (!is_known)
      error(member_path(path, it.key()),
            "unknown key \"" + it.key() + "\" (known keys: " + quoted_list(known) + ")");
  }
  return true;
}

const Json* DocumentReader::required(const Json& object, const std::string& path,
                                     std::string_view key) {
  const Json* member = optional(object, key);
  if (member == nullptr) error(member_path(path, key), "required, but missing");
  return member;
}

const Json* DocumentReader::optional(const Json& object, std::string_view key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

std::optional<double> DocumentReader::number(const Json& value, const std::string& path) {
  if (!value.is_number()) {
    error(path, "expected a number, got " + describe_type(value));
    return std::nullopt;
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) {
    error(path, "must be finite");
    return std::nullopt;
  }
  return x;
}

std::optional<int> DocumentReader::integer(const Json& value, const std::string& path) {
  if (!value.is_number()) {
    error(path, "expected an integer, got " + describe_type(value));
    return std::nullopt;
  }
  constexpr double lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  if (value.is_number_unsigned()) {
    if (value.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
      error(path, "integer out of range");
      return std::nullopt;
    }
    return static_cast<int>(value.get<std::uint64_t>());
  }
  if (value.is_number_integer()) {
    const std::int64_t i = value.get<std::int64_t>();
    if (i < lo || i > hi) {
      error(path, "integer out of range");
      return std::nullopt;
    }
    return static_cast<int>(i);
  }
  const double x = value.get<double>();
  if (!std::isfinite(x) || std::floor(x) != x) {
    error(path, "expected an integer, got " + value.dump());
    return std::nullopt;
  }
  if (x < lo || x > hi) {
    error(path, "integer out of range");
    return std::nullopt;
  }
  return static_cast<int>(x);
}

std::optional<bool> DocumentReader::boolean(const Json& value, const std::string& path) {
  if (!value.is_boolean()) {
    error(path, "expected true or false, got " + describe_type(value));
    return std::nullopt;
  }
  return value.get<bool>();
}

std::optional<std::string> DocumentReader::string(const Json& value, const std::string& path) {
  if (!value.is_string()) {
    error(path, "expected a string, got " + describe_type(value));
    return std::nullopt;
  }
  return value.get<std::string>();
}

const Json* DocumentReader::array(const Json& value, const std::string& path) {
  if (!value.is_array()) {
    error(path, "expected an array, got " + describe_type(value));
    return nullptr;
  }
  return &value;
}

std::optional<std::vector<double>> DocumentReader::numbers(const Json& value,
                                                           const std::string& path,
                                                           std::size_t size) {
  if (array(value, path) == nullptr) return std::nullopt;
  if (size != 0 && value.size() != size) {
    error(path,
          "expected " + std::to_string(size) + " numbers, got " + std::to_string(value.size()));
    return std::nullopt;
  }
  std::vector<double> out;
  out.reserve(value.size());
  bool ok = true;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Json& item = value[i];
    // The element's path is spelled only for an error: most documents have none.
    if (item.is_number() && std::isfinite(item.get<double>())) {
      out.push_back(item.get<double>());
      continue;
    }
    number(item, element_path(path, i));
    ok = false;
    out.push_back(0.0);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<Eigen::Vector3d> DocumentReader::vector3(const Json& value, const std::string& path) {
  const std::optional<std::vector<double>> v = numbers(value, path, 3);
  if (!v) return std::nullopt;
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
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

void DocumentReader::description_and_truth(const Json& document, std::string& description,
                                           Json& truth) {
  if (const Json* d = optional(document, "description")) {
    if (std::optional<std::string> text = string(*d, "description")) description = *text;
  }
  if (const Json* t = optional(document, "truth")) {
    if (t->is_object())
      truth = *t;
    else
      error("truth", "expected an object, got " + describe_type(*t));
  }
}

std::optional<PoseFormat> DocumentReader::pose_format(const Json& document) {
  const std::size_t before = errors_.size();
  PoseFormat format;
  if (const Json* units = required(document, "", "units")) {
    if (object(*units, "units", {"length", "angle"})) {
      if (const Json* length = required(*units, "units", "length")) {
        if (std::optional<std::string> text = string(*length, "units.length")) {
          if (std::optional<LengthUnit> unit = parse_length_unit(*text))
            format.units.length = *unit;
          else
            error("units.length", "must be \"mm\" or \"m\", got \"" + *text + "\"");
        }
      }
      if (const Json* angle = required(*units, "units", "angle")) {
        if (std::optional<std::string> text = string(*angle, "units.angle")) {
          if (std::optional<AngleUnit> unit = parse_angle_unit(*text))
            format.units.angle = *unit;
          else
            error("units.angle", "must be \"deg\" or \"rad\", got \"" + *text + "\"");
        }
      }
    }
  }
  if (const Json* rotation = required(document, "", "rotation")) {
    if (std::optional<std::string> text = string(*rotation, "rotation")) {
      if (std::optional<RotationConvention> c = parse_rotation_convention(*text)) {
        format.rotation = *c;
        if (*c == RotationConvention::rotvec && format.units.angle == AngleUnit::degree &&
            errors_.size() == before)
          error("units.angle",
                "rotation \"rotvec\" is always in radians: set units.angle to \"rad\"");
      } else {
        error("rotation", "unknown rotation convention \"" + *text + "\"; one of " +
                              quoted_list({"Rx*Ry*Rz", "Rz*Ry*Rx", "kuka-abc", "Rz*Ry*Rz", "rotvec",
                                           "quaternion"}));
      }
    }
  }
  if (errors_.size() != before) return std::nullopt;
  return format;
}

std::optional<std::vector<double>> DocumentReader::pose(const Json& value, const std::string& path,
                                                        const PoseFormat& format) {
  const std::size_t size = pose_size(format.rotation);
  if (array(value, path) == nullptr) return std::nullopt;
  if (value.size() != size) {
    const std::string shape = format.rotation == RotationConvention::quaternion
                                  ? "[x, y, z, qw, qx, qy, qz]"
                                  : "[x, y, z, a, b, c]";
    error(path, "expected " + std::to_string(size) + " numbers " + shape + " for rotation \"" +
                    std::string(to_string(format.rotation)) + "\", got " +
                    std::to_string(value.size()));
    return std::nullopt;
  }
  std::optional<std::vector<double>> pose = numbers(value, path, size);
  if (!pose) return std::nullopt;
  const std::vector<double>& p = *pose;
  if (format.rotation == RotationConvention::quaternion) {
    const double norm = std::sqrt(p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]);
    if (std::abs(norm - 1.0) > 1e-3) {
      error(path, "the quaternion [qw, qx, qy, qz] must have unit length, got length " +
                      std::to_string(norm));
      return std::nullopt;
    }
  } else if (uses_angle_unit(format.rotation)) {
    // A controller reports angles within one turn; more means the declared unit is wrong.
    const bool degrees = format.units.angle == AngleUnit::degree;
    const double limit = degrees ? 360.0 : 2.0 * std::numbers::pi + 1e-9;
    for (std::size_t i = 3; i < 6; ++i) {
      if (std::abs(p[i]) > limit) {
        error(element_path(path, i),
              degrees ? "angle beyond ±360 degrees"
                      : "angle beyond ±2π radians: are these degrees? then set units.angle to "
                        "\"deg\"");
        return std::nullopt;
      }
    }
  }
  return pose;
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
