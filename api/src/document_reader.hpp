#pragma once
// Reading a JSON document field by field, collecting every error with the field's path instead
// of stopping at the first one. Shared by the problem, result and TCP parsers (private to api).
#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/pose.hpp"
#include "json_tape.hpp"

namespace handeye::api::detail {

using Json = handeye::api::Json;

std::string member_path(const std::string& object_path, std::string_view key);
std::string element_path(const std::string& array_path, std::size_t index);

// A field's JSON path, spelled only when an error names it: the readers pass a path down with
// every value they read, and most documents have no error at all. A path refers to its parent
// (and a root to its text), so it lives no longer than the call it is passed to.
class FieldPath {
 public:
  FieldPath(const std::string& text) : text_(text) {}  // implicit: spelled paths pass as they are
  FieldPath(const char* text) : text_(text) {}
  FieldPath member(std::string_view key) const { return {this, key, 0}; }
  FieldPath element(std::size_t index) const { return {this, {}, index + 1}; }
  std::string spell() const;
  operator std::string() const { return spell(); }

 private:
  FieldPath(const FieldPath* parent, std::string_view key, std::size_t element)
      : parent_(parent), key_(key), element_(element) {}
  const FieldPath* parent_ = nullptr;
  std::string_view text_;    // a root: the whole path
  std::string_view key_;     // a member: its key
  std::size_t element_ = 0;  // an element: its index + 1
};

using api::describe_type;

// Quoted, comma-separated list for messages: "\"mm\", \"m\"".
std::string quoted_list(std::initializer_list<std::string_view> names);

// The tree's side of the reading vocabulary; TapeValue (json_tape.hpp) has the same, so a
// document reader written once as a template over the value reads both.
inline double as_double(const Json& v) {
  return v.get<double>();
}
inline std::int64_t as_signed(const Json& v) {
  return v.get<std::int64_t>();
}
inline std::uint64_t as_unsigned(const Json& v) {
  return v.get<std::uint64_t>();
}
inline bool as_bool(const Json& v) {
  return v.get<bool>();
}
inline std::string as_string(const Json& v) {
  return v.get<std::string>();
}
inline const Json& as_json(const Json& v) {
  return v;
}
// The member of an object, or none (nullptr) when absent or not an object.
inline const Json* find_member(const Json& object, std::string_view key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}
template <class F>
void for_each_key(const Json& object, F f) {
  for (auto it = object.begin(); it != object.end(); ++it) f(std::string_view(it.key()));
}

inline double as_double(const TapeValue& v) {
  return v.as_double();
}
inline std::int64_t as_signed(const TapeValue& v) {
  return v.as_signed();
}
inline std::uint64_t as_unsigned(const TapeValue& v) {
  return v.as_unsigned();
}
inline bool as_bool(const TapeValue& v) {
  return v.as_bool();
}
inline std::string as_string(const TapeValue& v) {
  return std::string(v.as_string_view());
}
inline Json as_json(const TapeValue& v) {
  return v.to_json();
}
inline std::optional<TapeValue> find_member(const TapeValue& object, std::string_view key) {
  return object.find(key);
}
template <class F>
void for_each_key(const TapeValue& object, F f) {
  object.for_each_key(f);
}

// The value types a document reader reads: a tree value, or a value of a tape.
template <class V>
concept JsonValue = std::same_as<V, Json> || std::same_as<V, TapeValue>;

class DocumentReader {
 public:
  void error(std::string field, std::string message);
  const std::vector<DocumentError>& errors() const { return errors_; }
  std::vector<DocumentError> take_errors() { return std::move(errors_); }
  bool failed() const { return !errors_.empty(); }

  // Checks that `value` is an object; on success also reports every key not in `known`.
  template <JsonValue V>
  bool object(const V& value, const FieldPath& path, std::initializer_list<std::string_view> known);
  // The member (a pointer-like: const Json* or optional<TapeValue>), or none with an error
  // "required".
  template <JsonValue V>
  auto required(const V& object, const FieldPath& path, std::string_view key);
  // The member, or none when absent (no error).
  template <JsonValue V>
  static auto optional(const V& object, std::string_view key) {
    return find_member(object, key);
  }

  template <JsonValue V>
  std::optional<double> number(const V& value, const FieldPath& path);  // finite
  template <JsonValue V>
  std::optional<int> integer(const V& value, const FieldPath& path);
  template <JsonValue V>
  std::optional<bool> boolean(const V& value, const FieldPath& path);
  template <JsonValue V>
  std::optional<std::string> string(const V& value, const FieldPath& path);
  // `&value`, or nullptr with an error when it is not an array.
  template <JsonValue V>
  const V* array(const V& value, const FieldPath& path);
  // An array of exactly `size` finite numbers (size 0: any length).
  template <JsonValue V>
  std::optional<std::vector<double>> numbers(const V& value, const FieldPath& path,
                                             std::size_t size);
  template <JsonValue V>
  std::optional<Eigen::Vector3d> vector3(const V& value, const FieldPath& path);
  // Statistics of results: a number, or null for a non-finite one (read back as NaN).
  std::optional<double> statistic(const Json& value, const std::string& path);
  std::optional<Eigen::Vector3d> statistic_vector(const Json& value, const std::string& path);
  // Sets `target` from object[key] when that member is present.
  void statistic_member(const Json& object, const std::string& path, std::string_view key,
                        double& target);

  // The errors of a nested parser become this reader's; returns its value.
  template <class T>
  std::optional<T> adopt(Parsed<T> parsed) {
    for (DocumentError& e : parsed.errors) error(std::move(e.field), std::move(e.message));
    return std::move(parsed.value);
  }
  // The end of a parse: every error collected, or `value` when there is none.
  template <class T>
  Parsed<T> finish(T value) {
    Parsed<T> out;
    out.errors = take_errors();
    if (out.errors.empty()) out.value = std::move(value);
    return out;
  }
  // The optional "description" (a string) and "truth" (an object) of the input documents.
  template <JsonValue V>
  void description_and_truth(const V& document, std::string& description, Json& truth);

  // The top-level "units" and "rotation" of a document, both required.
  template <JsonValue V>
  std::optional<PoseFormat> pose_format(const V& document);
  // A pose [x, y, z, rotation...] of `format`: size, finiteness, a non-zero quaternion.
  template <JsonValue V>
  std::optional<std::vector<double>> pose(const V& value, const FieldPath& path,
                                          const PoseFormat& format);

 private:
  // numbers(): `value` is an array of `size` numbers (0: any length), else an error.
  template <JsonValue V>
  bool numbers_shape(const V& value, const FieldPath& path, std::size_t size);
  // numbers(): each element to out[i] (room for value.size()); an error for each bad one.
  template <JsonValue V>
  bool numbers_into(const V& value, const FieldPath& path, double* out);

  std::vector<DocumentError> errors_;
};

// ---- the templates' definitions (one for the tree and the tape) ----

template <JsonValue V>
bool DocumentReader::object(const V& value, const FieldPath& path,
                            std::initializer_list<std::string_view> known) {
  if (!value.is_object()) {
    error(path, "expected an object, got " + describe_type(value));
    return false;
  }
  for_each_key(value, [&](std::string_view key) {
    bool is_known = false;
    for (std::string_view k : known) is_known = is_known || key == k;
    if (!is_known)
      error(path.member(key),
            "unknown key \"" + std::string(key) + "\" (known keys: " + quoted_list(known) + ")");
  });
  return true;
}

template <JsonValue V>
auto DocumentReader::required(const V& object, const FieldPath& path, std::string_view key) {
  auto member = find_member(object, key);
  if (!member) error(path.member(key), "required, but missing");
  return member;
}

template <JsonValue V>
std::optional<double> DocumentReader::number(const V& value, const FieldPath& path) {
  if (!value.is_number()) {
    error(path, "expected a number, got " + describe_type(value));
    return std::nullopt;
  }
  const double x = as_double(value);
  if (!std::isfinite(x)) {
    error(path, "must be finite");
    return std::nullopt;
  }
  return x;
}

template <JsonValue V>
std::optional<int> DocumentReader::integer(const V& value, const FieldPath& path) {
  if (!value.is_number()) {
    error(path, "expected an integer, got " + describe_type(value));
    return std::nullopt;
  }
  constexpr double lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  if (value.is_number_unsigned()) {
    if (as_unsigned(value) > static_cast<std::uint64_t>(hi)) {
      error(path, "integer out of range");
      return std::nullopt;
    }
    return static_cast<int>(as_unsigned(value));
  }
  if (value.is_number_integer()) {
    const std::int64_t i = as_signed(value);
    if (i < lo || i > hi) {
      error(path, "integer out of range");
      return std::nullopt;
    }
    return static_cast<int>(i);
  }
  const double x = as_double(value);
  if (!std::isfinite(x) || std::floor(x) != x) {
    error(path, "expected an integer, got " + Json(x).dump());
    return std::nullopt;
  }
  if (x < lo || x > hi) {
    error(path, "integer out of range");
    return std::nullopt;
  }
  return static_cast<int>(x);
}

template <JsonValue V>
std::optional<bool> DocumentReader::boolean(const V& value, const FieldPath& path) {
  if (!value.is_boolean()) {
    error(path, "expected true or false, got " + describe_type(value));
    return std::nullopt;
  }
  return as_bool(value);
}

template <JsonValue V>
std::optional<std::string> DocumentReader::string(const V& value, const FieldPath& path) {
  if (!value.is_string()) {
    error(path, "expected a string, got " + describe_type(value));
    return std::nullopt;
  }
  return as_string(value);
}

template <JsonValue V>
const V* DocumentReader::array(const V& value, const FieldPath& path) {
  if (!value.is_array()) {
    error(path, "expected an array, got " + describe_type(value));
    return nullptr;
  }
  return &value;
}

template <JsonValue V>
bool DocumentReader::numbers_shape(const V& value, const FieldPath& path, std::size_t size) {
  if (array(value, path) == nullptr) return false;
  if (size != 0 && value.size() != size) {
    error(path,
          "expected " + std::to_string(size) + " numbers, got " + std::to_string(value.size()));
    return false;
  }
  return true;
}

template <JsonValue V>
bool DocumentReader::numbers_into(const V& value, const FieldPath& path, double* out) {
  bool ok = true;
  std::size_t i = 0;
  for (const auto& item : value) {
    // The element's path is spelled only for an error: most documents have none.
    if (item.is_number() && std::isfinite(as_double(item))) {
      out[i] = as_double(item);
    } else {
      number(item, path.element(i));
      ok = false;
    }
    ++i;
  }
  return ok;
}

template <JsonValue V>
std::optional<std::vector<double>> DocumentReader::numbers(const V& value, const FieldPath& path,
                                                           std::size_t size) {
  if (!numbers_shape(value, path, size)) return std::nullopt;
  std::vector<double> out(value.size());
  if (!numbers_into(value, path, out.data())) return std::nullopt;
  return out;
}

template <JsonValue V>
std::optional<Eigen::Vector3d> DocumentReader::vector3(const V& value, const FieldPath& path) {
  if (!numbers_shape(value, path, 3)) return std::nullopt;
  Eigen::Vector3d v;  // no vector on the heap: documents hold many of these
  if (!numbers_into(value, path, v.data())) return std::nullopt;
  return v;
}

template <JsonValue V>
void DocumentReader::description_and_truth(const V& document, std::string& description,
                                           Json& truth) {
  if (auto d = optional(document, "description")) {
    if (std::optional<std::string> text = string(*d, "description")) description = *text;
  }
  if (auto t = optional(document, "truth")) {
    if (t->is_object())
      truth = as_json(*t);
    else
      error("truth", "expected an object, got " + describe_type(*t));
  }
}

template <JsonValue V>
std::optional<PoseFormat> DocumentReader::pose_format(const V& document) {
  const std::size_t before = errors_.size();
  PoseFormat format;
  if (auto units = required(document, "", "units")) {
    if (object(*units, "units", {"length", "angle"})) {
      if (auto length = required(*units, "units", "length")) {
        if (std::optional<std::string> text = string(*length, "units.length")) {
          if (std::optional<LengthUnit> unit = parse_length_unit(*text))
            format.units.length = *unit;
          else
            error("units.length", "must be \"mm\" or \"m\", got \"" + *text + "\"");
        }
      }
      if (auto angle = required(*units, "units", "angle")) {
        if (std::optional<std::string> text = string(*angle, "units.angle")) {
          if (std::optional<AngleUnit> unit = parse_angle_unit(*text))
            format.units.angle = *unit;
          else
            error("units.angle", "must be \"deg\" or \"rad\", got \"" + *text + "\"");
        }
      }
    }
  }
  if (auto rotation = required(document, "", "rotation")) {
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

template <JsonValue V>
std::optional<std::vector<double>> DocumentReader::pose(const V& value, const FieldPath& path,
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
        error(path.element(i),
              degrees ? "angle beyond ±360 degrees"
                      : "angle beyond ±2π radians: are these degrees? then set units.angle to "
                        "\"deg\"");
        return std::nullopt;
      }
    }
  }
  return pose;
}

// Text -> JSON value -> document: the syntax errors of the text, or those of `parse`.
template <class Parse>
auto parse_document_text(std::string_view text, Parse parse)
    -> decltype(parse(std::declval<const Json&>())) {
  Parsed<Json> json = parse_json_text(text);
  if (!json.ok()) return {std::nullopt, std::move(json.errors)};
  return parse(*json.value);
}

// The tree forms of document_writer.hpp's write_vector, write_stat (null when not finite), ...
Json vector_to_json(const Eigen::Vector3d& v);
Json stat_to_json(double x);
Json stat_vector_to_json(const Eigen::Vector3d& v);
Json units_to_json(const Units& units);

}  // namespace handeye::api::detail
