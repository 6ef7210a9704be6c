#include "handeye/api/result_document.hpp"

#include <cmath>
#include <limits>

#include "document_reader.hpp"
#include "document_writer.hpp"
#include "handeye/api/diagnostic_document.hpp"

namespace handeye::api {

using detail::DocumentReader;
using detail::element_path;
using detail::member_path;

namespace {

// Agreement demanded between the matrix and the redundant forms of camera_to_end. The numbers
// are written with 17 significant digits, so a document we wrote agrees to ~1e-15.
constexpr double kRigidTolerance = 1e-6;

}  // namespace

namespace {

std::optional<Eigen::Isometry3d> read_matrix(DocumentReader& reader, const Json& value,
                                             const std::string& path) {
  if (reader.array(value, path) == nullptr) return std::nullopt;
  if (value.size() != 4) {
    reader.error(path,
                 "expected 4 rows of 4 numbers, got " + std::to_string(value.size()) + " rows");
    return std::nullopt;
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    std::optional<std::vector<double>> row = reader.numbers(value[r], element_path(path, r), 4);
    if (!row) return std::nullopt;
    for (int c = 0; c < 4; ++c) m(r, c) = (*row)[c];
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > kRigidTolerance) {
    reader.error(element_path(path, 3), "the last row of a rigid transform is [0, 0, 0, 1]");
    return std::nullopt;
  }
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  const double orthogonality = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > kRigidTolerance || rot.determinant() < 0) {
    reader.error(path, "the upper-left 3x3 block is not a rotation (|RᵀR − I| = " +
                           std::to_string(orthogonality) +
                           ", det = " + std::to_string(rot.determinant()) + ")");
    return std::nullopt;
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rot;
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

std::optional<Eigen::Isometry3d> read_camera_to_end(DocumentReader& reader, const Json& value,
                                                    const PoseFormat* format) {
  const std::string path = "camera_to_end";
  if (!reader.object(value, path, {"matrix", "translation", "rotation", "quaternion_wxyz"}))
    return std::nullopt;
  const Json* matrix = reader.required(value, path, "matrix");
  if (matrix == nullptr) return std::nullopt;
  std::optional<Eigen::Isometry3d> t = read_matrix(reader, *matrix, member_path(path, "matrix"));
  if (!t) return std::nullopt;
  const std::size_t before = reader.errors().size();
  if (const Json* v = DocumentReader::optional(value, "translation")) {
    const std::string p = member_path(path, "translation");
    if (std::optional<Eigen::Vector3d> tr = reader.vector3(*v, p)) {
      if ((*tr - t->translation()).norm() > kRigidTolerance * (1.0 + tr->norm()))
        reader.error(p, "disagrees with the matrix's last column");
    }
  }
  if (const Json* v = DocumentReader::optional(value, "rotation"); v && format) {
    const std::string p = member_path(path, "rotation");
    const std::size_t n = rotation_parameter_count(format->rotation);
    if (std::optional<std::vector<double>> r = reader.numbers(*v, p, n)) {
      const Eigen::Matrix3d rot =
          rotation_from_parameters(format->rotation, *r, format->units.angle);
      if (rotation_angle_between(rot, t->linear()) > kRigidTolerance)
        reader.error(p,
                     "disagrees with the matrix's rotation (in the declared \"rotation\" and "
                     "units.angle)");
    }
  }
  if (const Json* v = DocumentReader::optional(value, "quaternion_wxyz")) {
    const std::string p = member_path(path, "quaternion_wxyz");
    if (std::optional<std::vector<double>> q = reader.numbers(*v, p, 4)) {
      const Eigen::Quaterniond quat((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
      if (std::abs(quat.norm() - 1.0) > 1e-3)
        reader.error(p, "must have unit length");
      else if (rotation_angle_between(quat.normalized().toRotationMatrix(), t->linear()) >
               kRigidTolerance)
        reader.error(p, "disagrees with the matrix's rotation");
    }
  }
  if (reader.errors().size() != before) return std::nullopt;
  return t;
}

AxisStats read_axis_stats(DocumentReader& reader, const Json& value, const std::string& path) {
  AxisStats s;
  if (!reader.object(value, path, {"max", "min", "mean"})) return s;
  reader.statistic_member(value, path, "max", s.max);
  reader.statistic_member(value, path, "min", s.min);
  reader.statistic_member(value, path, "mean", s.mean);
  return s;
}

std::vector<PointResidual> read_points(DocumentReader& reader, const Json& value) {
  std::vector<PointResidual> points;
  const std::string path = "points";
  if (reader.array(value, path) == nullptr) return points;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string p = element_path(path, i);
    const Json& item = value[i];
    if (!reader.object(item, p, {"capture", "index", "residual", "error", "weight"})) continue;
    PointResidual r;
    if (const Json* v = reader.required(item, p, "capture"))
      r.capture = reader.string(*v, member_path(p, "capture")).value_or("");
    if (const Json* v = reader.required(item, p, "index"))
      r.index = reader.integer(*v, member_path(p, "index")).value_or(0);
    if (const Json* v = reader.required(item, p, "residual"))
      r.residual =
          reader.statistic_vector(*v, member_path(p, "residual")).value_or(Eigen::Vector3d::Zero());
    reader.statistic_member(item, p, "error", r.error);
    reader.statistic_member(item, p, "weight", r.weight);
    points.push_back(r);
  }
  return points;
}

std::vector<CaptureError> read_captures(DocumentReader& reader, const Json& value) {
  std::vector<CaptureError> captures;
  const std::string path = "captures";
  if (reader.array(value, path) == nullptr) return captures;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string p = element_path(path, i);
    const Json& item = value[i];
    if (!reader.object(item, p, {"capture", "mean_abs_error"})) continue;
    CaptureError c;
    if (const Json* v = reader.required(item, p, "capture"))
      c.capture = reader.string(*v, member_path(p, "capture")).value_or("");
    reader.statistic_member(item, p, "mean_abs_error", c.mean_abs_error);
    captures.push_back(c);
  }
  return captures;
}

Uncertainty read_uncertainty(DocumentReader& reader, const Json& value) {
  Uncertainty u;
  const std::string path = "uncertainty";
  if (!reader.object(
          value, path,
          {"available", "translation", "rotation_deg", "translation_norm", "rotation_norm_deg"}))
    return u;
  if (const Json* v = DocumentReader::optional(value, "available"))
    u.available = reader.boolean(*v, member_path(path, "available")).value_or(false);
  if (const Json* v = DocumentReader::optional(value, "translation"))
    u.translation = reader.statistic_vector(*v, member_path(path, "translation"))
                        .value_or(Eigen::Vector3d::Zero());
  if (const Json* v = DocumentReader::optional(value, "rotation_deg"))
    u.rotation_deg = reader.statistic_vector(*v, member_path(path, "rotation_deg"))
                         .value_or(Eigen::Vector3d::Zero());
  reader.statistic_member(value, path, "translation_norm", u.translation_norm);
  reader.statistic_member(value, path, "rotation_norm_deg", u.rotation_norm_deg);
  return u;
}

}  // namespace

namespace {

using detail::write_stat;
using detail::write_stat_vector;
using detail::write_vector;

template <class W>
void write_matrix(W& w, const Eigen::Isometry3d& transform) {
  const Eigen::Matrix4d m = transform.matrix();
  w.begin_array();
  for (int r = 0; r < 4; ++r) {
    w.begin_array();
    for (int c = 0; c < 4; ++c) w.value(m(r, c));
    w.end_array();
  }
  w.end_array();
}

template <class W>
void write_transform(W& w, const Eigen::Isometry3d& t, const PoseFormat& format) {
  Eigen::Quaterniond q(t.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  w.begin_object();
  w.key("matrix");
  write_matrix(w, t);
  w.key("translation");
  write_vector(w, t.translation());
  w.key("rotation");
  w.begin_array();
  for (double x : rotation_to_parameters(format.rotation, t.linear(), format.units.angle))
    w.value(x);
  w.end_array();
  w.key("quaternion_wxyz");
  w.begin_array();
  for (double x : {q.w(), q.x(), q.y(), q.z()}) w.value(x);
  w.end_array();
  w.end_object();
}

template <class W>
void write_axis_stats(W& w, const AxisStats& s) {
  w.begin_object();
  w.key("max");
  write_stat(w, s.max);
  w.key("min");
  write_stat(w, s.min);
  w.key("mean");
  write_stat(w, s.mean);
  w.end_object();
}

// The one definition of the result document's keys, order and values.
template <class W>
void write_result(W& w, const HandEyeResult& result) {
  w.begin_object();
  w.key("success");
  w.value(result.success);
  w.key("method");
  w.value(to_string(result.method));
  w.key("units");
  detail::write_units(w, result.format.units);
  w.key("rotation");
  w.value(to_string(result.format.rotation));
  w.key("camera_to_end");
  write_transform(w, result.camera_to_end, result.format);
  w.key("iterations");
  w.value(result.iterations);
  w.key("converged");
  w.value(result.converged);
  w.key("mean_abs_error");
  write_stat(w, result.mean_abs_error);
  w.key("rms_error");
  write_stat(w, result.rms_error);
  w.key("axis_errors");
  w.begin_object();
  w.key("x");
  write_axis_stats(w, result.axis_errors.x);
  w.key("y");
  write_axis_stats(w, result.axis_errors.y);
  w.key("z");
  write_axis_stats(w, result.axis_errors.z);
  w.end_object();
  w.key("suspect_touch_points");
  w.begin_array();
  for (int i : result.suspect_touch_points) w.value(i);
  w.end_array();
  w.key("captures");
  w.begin_array();
  for (const CaptureError& c : result.captures) {
    w.begin_object();
    w.key("capture");
    w.value(c.capture);
    w.key("mean_abs_error");
    write_stat(w, c.mean_abs_error);
    w.end_object();
  }
  w.end_array();
  w.key("points");
  w.begin_array();
  for (const PointResidual& p : result.points) {
    w.begin_object();
    w.key("capture");
    w.value(p.capture);
    w.key("index");
    w.value(p.index);
    w.key("residual");
    write_stat_vector(w, p.residual);
    w.key("error");
    write_stat(w, p.error);
    w.key("weight");
    write_stat(w, p.weight);
    w.end_object();
  }
  w.end_array();
  const Uncertainty& u = result.uncertainty;
  w.key("uncertainty");
  w.begin_object();
  w.key("available");
  w.value(u.available);
  w.key("translation");
  write_stat_vector(w, u.translation);
  w.key("rotation_deg");
  write_stat_vector(w, u.rotation_deg);
  w.key("translation_norm");
  write_stat(w, u.translation_norm);
  w.key("rotation_norm_deg");
  write_stat(w, u.rotation_norm_deg);
  w.end_object();
  w.key("diagnostics");
  detail::write_diagnostics(w, result.diagnostics);
  w.end_object();
}

}  // namespace

Json transform_matrix_to_json(const Eigen::Isometry3d& transform) {
  return detail::tree([&](detail::TreeWriter& w) { write_matrix(w, transform); });
}

Json transform_to_json(const Eigen::Isometry3d& transform, const PoseFormat& format) {
  return detail::tree([&](detail::TreeWriter& w) { write_transform(w, transform, format); });
}

Json result_document_to_json(const HandEyeResult& result) {
  return detail::tree([&](detail::TreeWriter& w) { write_result(w, result); });
}

std::string result_document_text(const HandEyeResult& result) {
  std::string text;
  text.reserve(2048 + 192 * result.points.size());
  detail::TextWriter w(text);
  write_result(w, result);
  return text;
}

Parsed<HandEyeResult> parse_result_document(const Json& document) {
  Parsed<HandEyeResult> out;
  DocumentReader reader;
  HandEyeResult result;
  if (!reader.object(
          document, "",
          {"success", "method", "units", "rotation", "camera_to_end", "iterations", "converged",
           "mean_abs_error", "rms_error", "axis_errors", "suspect_touch_points", "captures",
           "points", "uncertainty", "diagnostics"})) {
    out.errors = reader.take_errors();
    return out;
  }
  if (const Json* v = reader.required(document, "", "success"))
    result.success = reader.boolean(*v, "success").value_or(false);
  if (const Json* v = reader.required(document, "", "method")) {
    if (std::optional<std::string> name = reader.string(*v, "method")) {
      if (std::optional<SolverMethod> m = parse_solver_method(*name))
        result.method = *m;
      else
        reader.error("method", "unknown method \"" + *name + "\"");
    }
  }
  const std::optional<PoseFormat> format = reader.pose_format(document);
  if (format) result.format = *format;
  if (const Json* v = reader.required(document, "", "camera_to_end")) {
    if (std::optional<Eigen::Isometry3d> t =
            read_camera_to_end(reader, *v, format ? &*format : nullptr))
      result.camera_to_end = *t;
  }
  if (const Json* v = DocumentReader::optional(document, "iterations")) {
    if (std::optional<int> n = reader.integer(*v, "iterations")) {
      if (*n < 0)
        reader.error("iterations", "must not be negative");
      else
        result.iterations = *n;
    }
  }
  if (const Json* v = DocumentReader::optional(document, "converged"))
    result.converged = reader.boolean(*v, "converged").value_or(false);
  reader.statistic_member(document, "", "mean_abs_error", result.mean_abs_error);
  reader.statistic_member(document, "", "rms_error", result.rms_error);
  if (const Json* v = DocumentReader::optional(document, "axis_errors")) {
    if (reader.object(*v, "axis_errors", {"x", "y", "z"})) {
      if (const Json* a = DocumentReader::optional(*v, "x"))
        result.axis_errors.x = read_axis_stats(reader, *a, "axis_errors.x");
      if (const Json* a = DocumentReader::optional(*v, "y"))
        result.axis_errors.y = read_axis_stats(reader, *a, "axis_errors.y");
      if (const Json* a = DocumentReader::optional(*v, "z"))
        result.axis_errors.z = read_axis_stats(reader, *a, "axis_errors.z");
    }
  }
  if (const Json* v = DocumentReader::optional(document, "suspect_touch_points")) {
    if (reader.array(*v, "suspect_touch_points") != nullptr) {
      for (std::size_t i = 0; i < v->size(); ++i)
        if (std::optional<int> n = reader.integer((*v)[i], element_path("suspect_touch_points", i)))
          result.suspect_touch_points.push_back(*n);
    }
  }
  if (const Json* v = DocumentReader::optional(document, "captures"))
    result.captures = read_captures(reader, *v);
  if (const Json* v = DocumentReader::optional(document, "points"))
    result.points = read_points(reader, *v);
  if (const Json* v = DocumentReader::optional(document, "uncertainty"))
    result.uncertainty = read_uncertainty(reader, *v);
  if (const Json* v = DocumentReader::optional(document, "diagnostics")) {
    if (auto diagnostics = reader.adopt(parse_diagnostics(*v, "diagnostics")))
      result.diagnostics = std::move(*diagnostics);
  }
  return reader.finish(std::move(result));
}

Parsed<HandEyeResult> parse_result_document_text(std::string_view text) {
  return detail::parse_document_text(text, parse_result_document);
}

}  // namespace handeye::api
