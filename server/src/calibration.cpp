#include "calibration.hpp"

#include <set>

#include "body_fields.hpp"
#include "handeye/api/board_document.hpp"
#include "handeye/api/problem_document.hpp"
#include "handeye/api/solver_options_document.hpp"
#include "jobs.hpp"
#include "store.hpp"

namespace handeye::server {

nlohmann::json board_to_json(const BoardSpec& spec) {
  return from_document(api::board_document_to_json(spec));
}

BoardSpec board_from_json(const nlohmann::json& value, const std::string& path) {
  api::Parsed<BoardSpec> parsed = api::parse_board_document(to_document(value), path);
  if (!parsed.ok()) {
    const api::DocumentError& first = parsed.errors.front();
    ApiError error(422, "invalid_board", first.message, first.field.empty() ? path : first.field,
                   "fix the board specification (docs/vision.md)");
    nlohmann::json all = nlohmann::json::array();
    for (const api::DocumentError& e : parsed.errors)
      all.push_back({{"field", e.field}, {"message", e.message}});
    error.extra["errors"] = all;
    throw error;
  }
  return *parsed.value;
}

namespace {

// Rewrites a problem-document field path of the probe document into the create body's.
std::string probe_field(const std::string& field) {
  if (field.rfind("captures[", 0) == 0) {
    const std::size_t close = field.find(']');
    return "poses[" + field.substr(9, close - 9) + "]" +
           (field.size() > close + 1 && field.compare(close + 1, 5, ".pose") == 0
                ? field.substr(close + 6)
                : "");
  }
  return field;
}

}  // namespace

nlohmann::json make_calibration(const nlohmann::json& body, const BoardSpec& default_board) {
  require_object(body, {"name", "units", "rotation", "board", "solver", "poses", "touch_sigma"});
  const std::string name = optional_string(body, "name").value_or("");
  const std::optional<double> touch_sigma = optional_positive(body, "touch_sigma");
  if (!body.contains("units"))
    throw ApiError(400, "missing_field", "the pose units are required", "units",
                   "add \"units\": {\"length\": \"mm\", \"angle\": \"deg\"}");
  if (!body.contains("rotation"))
    throw ApiError(400, "missing_field", "the rotation convention is required", "rotation",
                   "add \"rotation\", e.g. \"Rz*Ry*Rx\" (see openapi.yaml)");
  nlohmann::json poses = body.value("poses", nlohmann::json::array());
  if (!poses.is_array())
    throw ApiError(400, "invalid_type", "expected an array of poses, got " + describe(poses),
                   "poses", "send [[x, y, z, a, b, c], ...] in the calibration's units");

  // The problem document's own parser validates units, rotation, poses and solver options: a
  // probe document with the poses as captures and one dummy point each.
  api::Json probe = {{"units", to_document(body["units"])},
                     {"rotation", to_document(body["rotation"])},
                     {"touch_points", api::Json::array({{{"index", 0}, {"base", {0, 0, 0}}}})}};
  api::Json captures = api::Json::array();
  for (std::size_t i = 0; i < poses.size(); ++i)
    captures.push_back({{"id", "pose" + std::to_string(i)},
                        {"pose", to_document(poses[i])},
                        {"points", api::Json::array({{{"index", 0}, {"camera", {0, 0, 1}}}})}});
  if (captures.empty())
    captures.push_back({{"id", "probe"},
                        {"pose", api::Json::array({0, 0, 0, 0, 0, 0})},
                        {"points", api::Json::array({{{"index", 0}, {"camera", {0, 0, 1}}}})}});
  probe["captures"] = captures;
  if (body.contains("solver")) probe["solver"] = to_document(body["solver"]);
  api::Parsed<api::ProblemDocument> parsed = api::parse_problem_document(probe);
  if (!parsed.ok()) {
    for (const api::DocumentError& e : parsed.errors) {
      // Without taught poses the probe's placeholder pose may not fit a quaternion: skip it.
      if (poses.empty() && e.field.rfind("captures", 0) == 0) continue;
      ApiError error(422, "invalid_field", e.message, probe_field(e.field),
                     "see the calibration schema in openapi.yaml");
      nlohmann::json all = nlohmann::json::array();
      for (const api::DocumentError& each : parsed.errors)
        all.push_back({{"field", probe_field(each.field)}, {"message", each.message}});
      error.extra["errors"] = all;
      throw error;
    }
  }
  const BoardSpec board =
      body.contains("board") ? board_from_json(body["board"], "board") : default_board;
  nlohmann::json calibration = {{"id", new_id("cal_")},
                                {"name", name},
                                {"created_at", utc_timestamp()},
                                {"units", body["units"]},
                                {"rotation", body["rotation"]},
                                {"board", board_to_json(board)},
                                {"poses", poses}};
  if (touch_sigma) calibration["touch_sigma"] = *touch_sigma;
  calibration["solver"] = parsed.ok()
                              ? from_document(api::solver_options_to_json(parsed.value->options))
                              : nlohmann::json(body.value("solver", nlohmann::json::object()));
  return calibration;
}

PoseFormat calibration_format(const nlohmann::json& calibration) {
  PoseFormat format;
  format.rotation = *parse_rotation_convention(calibration["rotation"].get<std::string>());
  format.units.length = *parse_length_unit(calibration["units"]["length"].get<std::string>());
  if (calibration["units"].contains("angle"))
    format.units.angle = *parse_angle_unit(calibration["units"]["angle"].get<std::string>());
  return format;
}

BoardSpec calibration_board(const nlohmann::json& calibration) {
  return board_from_json(calibration["board"], "board");
}

api::Json assemble_problem(Store& store, const nlohmann::json& calibration,
                           const nlohmann::json& solver) {
  api::Json touch = api::Json::array();
  std::set<int> touched;
  // A touch point's σ: its own, else the calibration's (joint refinement, docs/solver.md).
  const nlohmann::json default_sigma = calibration.value("touch_sigma", nlohmann::json());
  for (const nlohmann::json& t : store.touch_points(calibration["id"].get<std::string>()))
    if (touched.insert(t["index"].get<int>()).second) {
      api::Json point = {{"index", t["index"].get<int>()},
                         {"base", t["base"].get<std::vector<double>>()}};
      const nlohmann::json sigma = t.value("sigma", default_sigma);
      if (sigma.is_number()) point["sigma"] = sigma.get<double>();
      touch.push_back(std::move(point));
    }
  api::Json captures = api::Json::array();
  for (const nlohmann::json& c : store.captures(calibration["id"].get<std::string>())) {
    // The problem document pairs every capture point with a touch point: circles that were
    // seen but not touched stay in the store (and the detection) but not in the problem.
    api::Json capture = to_document(c["capture"]);
    api::Json points = api::Json::array();
    for (const api::Json& p : capture["points"])
      if (touched.count(p["index"].get<int>())) points.push_back(p);
    capture["points"] = points;
    captures.push_back(capture);
  }
  api::Json problem = {
      {"description", "calibration " + calibration["id"].get<std::string>() +
                          (calibration.value("name", "").empty()
                               ? ""
                               : " (" + calibration["name"].get<std::string>() + ")")},
      {"units", api::Json::parse(calibration["units"].dump())},
      {"rotation", calibration["rotation"].get<std::string>()},
      {"touch_points", touch},
      {"captures", captures},
      {"solver", api::Json::parse((solver.is_null() ? calibration["solver"] : solver).dump())}};
  return problem;
}

nlohmann::json require_calibration(Store& store, const std::string& id) {
  std::optional<nlohmann::json> calibration = store.calibration(id);
  if (!calibration)
    throw ApiError(404, "calibration_not_found", "no calibration '" + id + "'", "id",
                   "GET /v1/calibrations lists the calibrations");
  return *calibration;
}

}  // namespace handeye::server
