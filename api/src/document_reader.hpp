#pragma once
// Reading a JSON document field by field, collecting every error with the field's path instead
// of stopping at the first one. Shared by the problem, result and TCP parsers (private to api).
#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/pose.hpp"

namespace handeye::api::detail {

using Json = handeye::api::Json;

std::string member_path(const std::string& object_path, std::string_view key);
std::string element_path(const std::string& array_path, std::size_t index);

using api::describe_type;

class DocumentReader {
 public:
  void error(std::string field, std::string message);
  const std::vector<DocumentError>& errors() const { return errors_; }
  std::vector<DocumentError> take_errors() { return std::move(errors_); }
  bool failed() const { return !errors_.empty(); }

  // Checks that `value` is an object; on success also reports every key not in `known`.
  bool object(const Json& value, const std::string& path,
              std::initializer_list<std::string_view> known);
  // The member, or nullptr with an error "required".
  const Json* required(const Json& object, const std::string& path, std::string_view key);
  // The member, or nullptr when absent (no error).
  static const Json* optional(const Json& object, std::string_view key);

  std::optional<double> number(const Json& value, const std::string& path);  // finite
  std::optional<int> integer(const Json& value, const std::string& path);
  std::optional<bool> boolean(const Json& value, const std::string& path);
  std::optional<std::string> string(const Json& value, const std::string& path);
  const Json* array(const Json& value, const std::string& path);  // nullptr when not an array
  // An array of exactly `size` finite numbers (size 0: any length).
  std::optional<std::vector<double>> numbers(const Json& value, const std::string& path,
                                             std::size_t size);
  std::optional<Eigen::Vector3d> vector3(const Json& value, const std::string& path);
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
  void description_and_truth(const Json& document, std::string& description, Json& truth);

  // The top-level "units" and "rotation" of a document, both required.
  std::optional<PoseFormat> pose_format(const Json& document);
  // A pose [x, y, z, rotation...] of `format`: size, finiteness, a non-zero quaternion.
  std::optional<std::vector<double>> pose(const Json& value, const std::string& path,
                                          const PoseFormat& format);

 private:
  std::vector<DocumentError> errors_;
};

// Text -> JSON value -> document: the syntax errors of the text, or those of `parse`.
template <class Parse>
auto parse_document_text(std::string_view text, Parse parse)
    -> decltype(parse(std::declval<const Json&>())) {
  Parsed<Json> json = parse_json_text(text);
  if (!json.ok()) return {std::nullopt, std::move(json.errors)};
  return parse(*json.value);
}

// Quoted, comma-separated list for messages: "\"mm\", \"m\"".
std::string quoted_list(std::initializer_list<std::string_view> names);

// The tree forms of document_writer.hpp's write_vector, write_stat (null when not finite), ...
Json vector_to_json(const Eigen::Vector3d& v);
Json stat_to_json(double x);
Json stat_vector_to_json(const Eigen::Vector3d& v);
Json units_to_json(const Units& units);

}  // namespace handeye::api::detail
