#include "handeye/api/tcp_document.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "document_reader.hpp"
#include "handeye/api/diagnostic_document.hpp"

namespace handeye::api {

using detail::DocumentReader;
using detail::element_path;
using detail::member_path;
using detail::stat_to_json;
using detail::stat_vector_to_json;
using detail::vector_to_json;

namespace {

TcpOptions read_options(DocumentReader& reader, const Json& value) {
  TcpOptions options;
  const std::string path = "solver";
  if (!reader.object(value, path, {"min_poses", "min_singular_value", "warn_singular_value"}))
    return options;
  if (const Json* v = DocumentReader::optional(value, "min_poses")) {
    if (std::optional<int> n = reader.integer(*v, member_path(path, "min_poses"))) {
      if (*n < 3)
        reader.error(member_path(path, "min_poses"),
                     "must be at least 3 (three orientations about two axes are the minimum)");
      else
        options.min_poses = *n;
    }
  }
  for (auto [key, target] :
       {std::pair<std::string_view, double*>{"min_singular_value", &options.min_singular_value},
        {"warn_singular_value", &options.warn_singular_value}}) {
    if (const Json* v = DocumentReader::optional(value, key)) {
      if (std::optional<double> x = reader.number(*v, member_path(path, key))) {
        if (*x < 0)
          reader.error(member_path(path, key), "must not be negative");
        else
          *target = *x;
      }
    }
  }
  return options;
}

}  // namespace

Parsed<TcpDocument> parse_tcp_document(const Json& document) {
  Parsed<TcpDocument> out;
  DocumentReader reader;
  TcpDocument doc;
  if (!reader.object(document, "",
                     {"units", "rotation", "poses", "solver", "description", "truth"})) {
    out.errors = reader.take_errors();
    return out;
  }
  const std::optional<PoseFormat> format = reader.pose_format(document);
  if (format) doc.problem.format = *format;
  if (const Json* poses = reader.required(document, "", "poses")) {
    if (reader.array(*poses, "poses") != nullptr) {
      std::map<std::string, std::string> ids;
      for (std::size_t i = 0; i < poses->size(); ++i) {
        const std::string p = element_path("poses", i);
        const Json& item = (*poses)[i];
        if (!reader.object(item, p, {"id", "pose"})) continue;
        TcpPose pose;
        if (const Json* id = reader.required(item, p, "id")) {
          if (std::optional<std::string> text = reader.string(*id, member_path(p, "id"))) {
            pose.id = *text;
            if (text->empty())
              reader.error(member_path(p, "id"), "must not be empty");
            else if (auto [it, fresh] = ids.emplace(*text, p); !fresh)
              reader.error(member_path(p, "id"),
                           "pose id \"" + *text + "\" is used twice (also " + it->second + ")");
          }
        }
        if (const Json* v = reader.required(item, p, "pose"); v && format) {
          if (std::optional<std::vector<double>> values =
                  reader.pose(*v, member_path(p, "pose"), *format))
            pose.pose = *values;
        }
        doc.problem.poses.push_back(std::move(pose));
      }
    }
  }
  if (const Json* solver = DocumentReader::optional(document, "solver"))
    doc.options = read_options(reader, *solver);
  // Counted after the options, whose min_poses sets the bar.
  if (!reader.failed() &&
      doc.problem.poses.size() < static_cast<std::size_t>(doc.options.min_poses))
    reader.error("poses", "need at least " + std::to_string(doc.options.min_poses) +
                              " touches of the same point, got " +
                              std::to_string(doc.problem.poses.size()));
  reader.description_and_truth(document, doc.description, doc.truth);
  return reader.finish(std::move(doc));
}

Parsed<TcpDocument> parse_tcp_document_text(std::string_view text) {
  return detail::parse_document_text(text, parse_tcp_document);
}

Json tcp_document_to_json(const TcpDocument& document) {
  Json poses = Json::array();
  for (const TcpPose& p : document.problem.poses) poses.push_back({{"id", p.id}, {"pose", p.pose}});
  Json out = {{"units", detail::units_to_json(document.problem.format.units)},
              {"rotation", std::string(to_string(document.problem.format.rotation))},
              {"poses", std::move(poses)},
              {"solver",
               {{"min_poses", document.options.min_poses},
                {"min_singular_value", document.options.min_singular_value},
                {"warn_singular_value", document.options.warn_singular_value}}}};
  if (!document.description.empty()) out["description"] = document.description;
  if (!document.truth.is_null()) out["truth"] = document.truth;
  return out;
}

Json tcp_result_document_to_json(const TcpResult& result) {
  Json residuals = Json::array();
  for (const TcpTouchResidual& r : result.residuals)
    residuals.push_back({{"pose", r.pose},
                         {"residual", stat_vector_to_json(r.residual)},
                         {"error", stat_to_json(r.error)}});
  return Json{{"success", result.success},
              {"units", detail::units_to_json(result.format.units)},
              {"rotation", std::string(to_string(result.format.rotation))},
              {"tcp_in_end", vector_to_json(result.tcp_in_end)},
              {"tcp_sigma", stat_vector_to_json(result.tcp_sigma)},
              {"point_in_base", vector_to_json(result.point_in_base)},
              {"rms_error", stat_to_json(result.rms_error)},
              {"max_error", stat_to_json(result.max_error)},
              {"min_singular_value", stat_to_json(result.min_singular_value)},
              {"noise_gain", stat_to_json(result.noise_gain)},
              {"rotation_spread_deg", stat_to_json(result.rotation_spread_deg)},
              {"residuals", std::move(residuals)},
              {"diagnostics", diagnostics_to_json(result.diagnostics)}};
}

Parsed<TcpResult> parse_tcp_result_document(const Json& document) {
  Parsed<TcpResult> out;
  DocumentReader reader;
  TcpResult result;
  if (!reader.object(document, "",
                     {"success", "units", "rotation", "tcp_in_end", "tcp_sigma", "point_in_base",
                      "rms_error", "max_error", "min_singular_value", "noise_gain",
                      "rotation_spread_deg", "residuals", "diagnostics"})) {
    out.errors = reader.take_errors();
    return out;
  }
  if (const Json* v = reader.required(document, "", "success"))
    result.success = reader.boolean(*v, "success").value_or(false);
  if (std::optional<PoseFormat> format = reader.pose_format(document)) result.format = *format;
  if (const Json* v = reader.required(document, "", "tcp_in_end"))
    result.tcp_in_end = reader.vector3(*v, "tcp_in_end").value_or(Eigen::Vector3d::Zero());
  if (const Json* v = reader.required(document, "", "point_in_base"))
    result.point_in_base = reader.vector3(*v, "point_in_base").value_or(Eigen::Vector3d::Zero());
  if (const Json* v = DocumentReader::optional(document, "tcp_sigma"))
    result.tcp_sigma = reader.statistic_vector(*v, "tcp_sigma").value_or(Eigen::Vector3d::Zero());
  reader.statistic_member(document, "", "rms_error", result.rms_error);
  reader.statistic_member(document, "", "max_error", result.max_error);
  reader.statistic_member(document, "", "min_singular_value", result.min_singular_value);
  reader.statistic_member(document, "", "noise_gain", result.noise_gain);
  reader.statistic_member(document, "", "rotation_spread_deg", result.rotation_spread_deg);
  if (const Json* v = DocumentReader::optional(document, "residuals")) {
    if (reader.array(*v, "residuals") != nullptr) {
      for (std::size_t i = 0; i < v->size(); ++i) {
        const std::string p = element_path("residuals", i);
        const Json& item = (*v)[i];
        if (!reader.object(item, p, {"pose", "residual", "error"})) continue;
        TcpTouchResidual r;
        if (const Json* x = reader.required(item, p, "pose"))
          r.pose = reader.string(*x, member_path(p, "pose")).value_or("");
        if (const Json* x = reader.required(item, p, "residual"))
          r.residual = reader.statistic_vector(*x, member_path(p, "residual"))
                           .value_or(Eigen::Vector3d::Zero());
        if (const Json* x = reader.required(item, p, "error"))
          r.error = reader.statistic(*x, member_path(p, "error")).value_or(0.0);
        result.residuals.push_back(std::move(r));
      }
    }
  }
  if (const Json* v = DocumentReader::optional(document, "diagnostics")) {
    if (auto diagnostics = reader.adopt(parse_diagnostics(*v, "diagnostics")))
      result.diagnostics = std::move(*diagnostics);
  }
  return reader.finish(std::move(result));
}

Parsed<TcpResult> parse_tcp_result_document_text(std::string_view text) {
  return detail::parse_document_text(text, parse_tcp_result_document);
}

}  // namespace handeye::api
