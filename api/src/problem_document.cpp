#include "handeye/api/problem_document.hpp"

#include <map>
#include <set>

#include "document_reader.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/api/solver_options_document.hpp"
#include "handeye/core/covariance.hpp"
#include "json_tape.hpp"
#include "solver_options_reader.hpp"

namespace handeye::api {

using detail::DocumentReader;
using detail::element_path;
using detail::FieldPath;
using detail::Json;

namespace {

// A capture point's covariance: 3x3, row-major, as nine numbers (length unit squared), symmetric
// and positive definite.
template <detail::JsonValue V>
std::optional<Eigen::Matrix3d> read_covariance(DocumentReader& reader, const V& value,
                                               const FieldPath& path) {
  const std::optional<std::vector<double>> v = reader.numbers(value, path, 9);
  if (!v) return std::nullopt;
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = (*v)[static_cast<std::size_t>(3 * r + c)];
  const std::string_view why = covariance_problem(m);  // the numbers are finite here
  if (why == "is not symmetric") {
    reader.error(path, "must be symmetric (row-major 3x3: element 1 = element 3, 2 = 6, 5 = 7)");
    return std::nullopt;
  }
  if (!why.empty()) {
    reader.error(path, "must be positive definite (a variance in every direction)");
    return std::nullopt;
  }
  return m;
}

std::string index_list(const std::map<int, std::size_t>& indices) {
  std::string text;
  for (const auto& [index, path] : indices) {
    if (!text.empty()) text += ", ";
    text += std::to_string(index);
  }
  return text;
}

// touch_points: index -> the element that declared it (for duplicate messages).
template <detail::JsonValue V>
std::vector<TouchPoint> read_touch_points(DocumentReader& reader, const V& value,
                                          std::map<int, std::size_t>& declared) {
  std::vector<TouchPoint> touch_points;
  const FieldPath path("touch_points");
  if (reader.array(value, path) == nullptr) return touch_points;
  if (value.empty()) reader.error(path, "must list at least one touch point");
  std::size_t i = 0;
  for (const auto& item : value) {
    const FieldPath p = path.element(i++);
    if (!reader.object(item, p, {"index", "base", "sigma"})) continue;
    TouchPoint touch;
    if (auto index = reader.required(item, p, "index")) {
      if (std::optional<int> n = reader.integer(*index, p.member("index"))) {
        touch.index = *n;
        if (*n < 0) {
          reader.error(p.member("index"), "must not be negative");
        } else if (auto [it, fresh] = declared.emplace(*n, i - 1); !fresh) {
          reader.error(p.member("index"), "touch point " + std::to_string(*n) +
                                              " is listed twice (also " +
                                              element_path("touch_points", it->second) + ")");
        }
      }
    }
    if (auto base = reader.required(item, p, "base")) {
      if (std::optional<Eigen::Vector3d> v = reader.vector3(*base, p.member("base")))
        touch.base = *v;
    }
    if (auto sigma = DocumentReader::optional(item, "sigma")) {
      if (std::optional<double> v = reader.number(*sigma, p.member("sigma"))) {
        if (*v > 0.0)
          touch.sigma = *v;
        else
          reader.error(p.member("sigma"), "must be greater than 0 (a standard error)");
      }
    }
    touch_points.push_back(touch);
  }
  return touch_points;
}

template <detail::JsonValue V>
std::vector<CapturePoint> read_capture_points(DocumentReader& reader, const V& value,
                                              const FieldPath& path,
                                              const std::map<int, std::size_t>& declared) {
  std::vector<CapturePoint> points;
  if (reader.array(value, path) == nullptr) return points;
  if (value.empty()) reader.error(path, "must list at least one point");
  std::set<int> seen;
  std::size_t i = 0;
  for (const auto& item : value) {
    const FieldPath p = path.element(i++);
    if (!reader.object(item, p, {"index", "camera", "covariance"})) continue;
    CapturePoint point;
    if (auto index = reader.required(item, p, "index")) {
      if (std::optional<int> n = reader.integer(*index, p.member("index"))) {
        point.index = *n;
        if (!declared.empty() && !declared.contains(*n))
          reader.error(p.member("index"), "no touch point has index " + std::to_string(*n) +
                                              " (touch_points lists " + index_list(declared) + ")");
        else if (!seen.insert(*n).second)
          reader.error(p.member("index"),
                       "point " + std::to_string(*n) + " is listed twice in this capture");
      }
    }
    if (auto camera = reader.required(item, p, "camera")) {
      if (std::optional<Eigen::Vector3d> v = reader.vector3(*camera, p.member("camera")))
        point.camera = *v;
    }
    if (auto covariance = DocumentReader::optional(item, "covariance"))
      point.covariance = read_covariance(reader, *covariance, p.member("covariance"));
    points.push_back(point);
  }
  return points;
}

template <detail::JsonValue V>
std::vector<Capture> read_captures(DocumentReader& reader, const V& value,
                                   const std::optional<PoseFormat>& format,
                                   const std::map<int, std::size_t>& declared) {
  std::vector<Capture> captures;
  const FieldPath path("captures");
  if (reader.array(value, path) == nullptr) return captures;
  if (value.empty()) reader.error(path, "must list at least one capture");
  std::map<std::string, std::size_t> ids;
  std::size_t i = 0;
  for (const auto& item : value) {
    const FieldPath p = path.element(i++);
    if (!reader.object(item, p, {"id", "pose", "points"})) continue;
    Capture capture;
    if (auto id = reader.required(item, p, "id")) {
      if (std::optional<std::string> text = reader.string(*id, p.member("id"))) {
        capture.id = *text;
        if (text->empty())
          reader.error(p.member("id"), "must not be empty");
        else if (auto [it, fresh] = ids.emplace(*text, i - 1); !fresh)
          reader.error(p.member("id"), "capture id \"" + *text + "\" is used twice (also " +
                                           element_path("captures", it->second) + ")");
      }
    }
    if (auto pose = reader.required(item, p, "pose")) {
      // Without a valid format the pose's size and angles cannot be checked.
      if (format) {
        if (std::optional<std::vector<double>> v = reader.pose(*pose, p.member("pose"), *format))
          capture.pose = *v;
      }
    }
    if (auto points = reader.required(item, p, "points"))
      capture.points = read_capture_points(reader, *points, p.member("points"), declared);
    captures.push_back(std::move(capture));
  }
  return captures;
}

// The problem document, once for both kinds of value (the tree and the tape).
template <detail::JsonValue V>
Parsed<ProblemDocument> read_problem_document(const V& document) {
  Parsed<ProblemDocument> out;
  DocumentReader reader;
  ProblemDocument doc;
  if (!reader.object(
          document, "",
          {"units", "rotation", "touch_points", "captures", "solver", "truth", "description"})) {
    out.errors = reader.take_errors();
    return out;
  }
  const std::optional<PoseFormat> format = reader.pose_format(document);
  if (format) doc.problem.format = *format;

  std::map<int, std::size_t> declared;
  if (auto touch = reader.required(document, "", "touch_points"))
    doc.problem.touch_points = read_touch_points(reader, *touch, declared);
  if (auto captures = reader.required(document, "", "captures"))
    doc.problem.captures = read_captures(reader, *captures, format, declared);

  if (auto solver = DocumentReader::optional(document, "solver")) {
    if (auto options = reader.adopt(detail::read_solver_options(*solver, "solver")))
      doc.options = *options;
  }
  reader.description_and_truth(document, doc.description, doc.truth);
  return reader.finish(std::move(doc));
}

}  // namespace

Parsed<ProblemDocument> parse_problem_document(const Json& document) {
  return read_problem_document(document);
}

Parsed<ProblemDocument> parse_problem_document_text(std::string_view text) {
  return read_problem_document_text(text).document;
}

ProblemText read_problem_document_text(std::string_view text) {
  ProblemText out;
  detail::JsonTape tape;
  if (tape.parse(text)) {
    out.document = read_problem_document(tape.root());
    out.without_tree = true;
    return out;
  }
  // Outside the tape's subset: the tree parser decides, and names any syntax error.
  Parsed<Json> json = parse_json_text(text);
  if (!json.ok()) {
    out.document.errors = std::move(json.errors);
    out.malformed = true;
    return out;
  }
  out.document = read_problem_document(*json.value);
  return out;
}

Json capture_point_to_json(const CapturePoint& p, double length_scale) {
  Json point = {{"index", p.index}, {"camera", detail::vector_to_json(length_scale * p.camera)}};
  if (p.covariance) {
    Json rows = Json::array();  // row-major, as read
    const double area_scale = length_scale * length_scale;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) rows.push_back((*p.covariance)(r, col) * area_scale);
    point["covariance"] = std::move(rows);
  }
  return point;
}

Json problem_document_to_json(const ProblemDocument& document) {
  const HandEyeProblem& problem = document.problem;
  Json touch_points = Json::array();
  for (const TouchPoint& t : problem.touch_points) {
    Json touch = {{"index", t.index}, {"base", detail::vector_to_json(t.base)}};
    if (t.sigma) touch["sigma"] = *t.sigma;
    touch_points.push_back(std::move(touch));
  }
  Json captures = Json::array();
  for (const Capture& c : problem.captures) {
    Json points = Json::array();
    for (const CapturePoint& p : c.points) points.push_back(capture_point_to_json(p));
    captures.push_back({{"id", c.id}, {"pose", c.pose}, {"points", std::move(points)}});
  }
  Json out = {{"units", detail::units_to_json(problem.format.units)},
              {"rotation", std::string(to_string(problem.format.rotation))},
              {"touch_points", std::move(touch_points)},
              {"captures", std::move(captures)},
              {"solver", solver_options_to_json(document.options)}};
  if (!document.description.empty()) out["description"] = document.description;
  if (!document.truth.is_null()) out["truth"] = document.truth;
  return out;
}

}  // namespace handeye::api
