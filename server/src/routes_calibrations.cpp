// Calibrations as resources (create, list, get, delete) and their touch points.
#include <filesystem>

#include "body_fields.hpp"
#include "calibration.hpp"
#include "daemon.hpp"

namespace handeye::server {
namespace {

Json summary(Daemon& d, const Json& calibration) {
  const std::string id = calibration["id"];
  Json out = calibration;
  out["capture_count"] = d.store->capture_count(id);
  out["touch_point_count"] = d.store->touch_points(id).size();
  out["results"] = d.store->results(id);
  const std::optional<Json> active = d.store->active();
  out["active"] = active && (*active)["calibration_id"] == id;
  return out;
}

// The touch point's board index from "index" or "corner".
int touch_index(const Json& body, const BoardSpec& board) {
  std::optional<int> index = optional_int(body, "index");
  std::optional<std::string> corner = optional_string(body, "corner");
  if (index && corner)
    throw ApiError(400, "ambiguous_field", "give either index or corner, not both", "corner",
                   "remove one of them");
  if (corner) {
    std::optional<BoardCorner> c = parse_board_corner(*corner);
    if (!c)
      throw ApiError(422, "invalid_value", "unknown corner '" + *corner + "'", "corner",
                     "use upper_left, upper_right, lower_left or lower_right");
    return board.corner_index(*c);
  }
  if (!index)
    throw ApiError(400, "missing_field", "name the circle by index or corner", "index",
                   "add \"index\": k or \"corner\": \"upper_left\"");
  if (*index < 0 || *index >= board.circle_count())
    throw ApiError(422, "out_of_range",
                   "circle index " + std::to_string(*index) + " is not on the board (0.." +
                       std::to_string(board.circle_count() - 1) + ")",
                   "index", "use a board circle index");
  return *index;
}

}  // namespace

// The robot's TCP position now, in the calibration's length unit.
Json robot_tcp_position(Daemon& d, const PoseFormat& format) {
  drivers::Robot& robot = d.devices->robot();
  const std::vector<double> tcp = d.devices->call("robot", [&robot] { return robot.tcp_pose(); });
  const double scale =
      millimetres_per(robot.pose_format().units.length) / millimetres_per(format.units.length);
  return Json::array({tcp[0] * scale, tcp[1] * scale, tcp[2] * scale});
}

void add_calibration_routes(Daemon& d) {
  d.router.add("POST", "/v1/calibrations", [&d](Request& request) {
    const BoardSpec board =
        d.simulation && d.simulation->scene.board ? d.simulation->scene.board->spec : BoardSpec{};
    Json calibration = make_calibration(request.json_body(), board);
    d.store->insert_calibration(calibration);
    Response r = Response::json(summary(d, calibration), 201);
    r.headers.emplace_back("Location", "/v1/calibrations/" + calibration["id"].get<std::string>());
    return r;
  });
  d.router.add("GET", "/v1/calibrations", [&d](Request&) {
    Json list = Json::array();
    for (const Json& c : d.store->calibrations()) list.push_back(summary(d, c));
    return Response::json({{"calibrations", list}});
  });
  d.router.add("GET", "/v1/calibrations/{id}", [&d](Request& request) {
    return Response::json(summary(d, require_calibration(*d.store, request.param("id"))));
  });
  d.router.add("DELETE", "/v1/calibrations/{id}", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    for (const Json& job : d.jobs->list())
      if (job["calibration_id"] == calibration["id"] &&
          (job["state"] == "running" || job["state"] == "queued"))
        throw ApiError(409, "job_running",
                       "job " + job["id"].get<std::string>() + " is running on this calibration",
                       "id", "POST /v1/jobs/" + job["id"].get<std::string>() + "/cancel first");
    d.store->delete_calibration(calibration["id"]);
    std::error_code ignored;
    std::filesystem::remove_all(
        std::filesystem::path(d.frames_dir()) / calibration["id"].get<std::string>(), ignored);
    Response r;
    r.status = 204;
    return r;
  });

  // Touch points.
  d.router.add("GET", "/v1/calibrations/{id}/touch-points", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    return Response::json({{"touch_points", d.store->touch_points(calibration["id"])}});
  });
  d.router.add(
      "POST", "/v1/calibrations/{id}/touch-points",
      [&d](Request& request) {
        const Json calibration = require_calibration(*d.store, request.param("id"));
        const Json body = request.json_body();
        require_object(body, {"index", "corner", "base", "from", "sigma"});
        std::optional<double> sigma = optional_positive(body, "sigma");
        const BoardSpec board = calibration_board(calibration);
        const int index = touch_index(body, board);
        const std::string from =
            optional_string(body, "from").value_or(body.contains("base") ? "body" : "robot");
        Json base;
        if (from == "body") {
          if (!body.contains("base"))
            throw ApiError(400, "missing_field", "from \"body\" needs the base coordinates", "base",
                           "add \"base\": [x, y, z] in the calibration's length unit");
          base = numbers_at(body["base"], 3, "base");
        } else if (from == "robot") {
          if (body.contains("base"))
            throw ApiError(400, "ambiguous_field", "from \"robot\" takes no base coordinates",
                           "base", "remove \"base\" or set \"from\": \"body\"");
          const PoseFormat format = calibration_format(calibration);
          base = robot_tcp_position(d, format);
          // The arm's stated touch σ, unless the body gives one: stored with the point, so the
          // problem document shows where each σ came from (the touch's own, else the
          // calibration's touch_sigma, else none).
          if (!sigma) {
            drivers::Robot& robot = d.devices->robot();
            const std::optional<double> mm =
                d.devices->call("robot", [&robot] { return robot.info().touch_sigma_mm; });
            if (mm) sigma = *mm / millimetres_per(format.units.length);
          }
        } else {
          throw ApiError(422, "invalid_value", "unknown source '" + from + "'", "from",
                         "use \"robot\" (the TCP now) or \"body\" (the base field)");
        }
        Json point = {{"index", index}, {"base", base}};
        if (sigma) point["sigma"] = *sigma;
        d.store->put_touch_point(calibration["id"], point, from);
        Json out = point;
        out["source"] = from;
        return Response::json(out, 201);
      },
      true);
  d.router.add("PUT", "/v1/calibrations/{id}/touch-points", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    const Json body = request.json_body();
    require_object(body, {"touch_points"});
    if (!body.contains("touch_points") || !body["touch_points"].is_array())
      throw ApiError(400, "invalid_type", "expected an array of {index, base}", "touch_points",
                     "send {\"touch_points\": [{\"index\": 0, \"base\": [x, y, z]}, ...]}");
    const BoardSpec board = calibration_board(calibration);
    std::vector<Json> points;
    std::set<int> seen;
    for (std::size_t i = 0; i < body["touch_points"].size(); ++i) {
      const std::string path = "touch_points[" + std::to_string(i) + "]";
      const Json& item = body["touch_points"][i];
      require_object(item, {"index", "corner", "base", "sigma"}, path);
      const std::optional<double> sigma = optional_positive(item, "sigma", path);
      int index = 0;
      try {
        index = touch_index(item, board);
      } catch (ApiError& e) {
        e.field = path + "." + e.field;
        throw;
      }
      if (!seen.insert(index).second)
        throw ApiError(422, "duplicate", "circle " + std::to_string(index) + " is listed twice",
                       path + ".index", "list each circle once");
      if (!item.contains("base"))
        throw ApiError(400, "missing_field", "the base coordinates are required", path + ".base",
                       "add \"base\": [x, y, z]");
      Json point = {{"index", index}, {"base", numbers_at(item["base"], 3, path + ".base")}};
      if (sigma) point["sigma"] = *sigma;
      points.push_back(std::move(point));
    }
    d.store->replace_touch_points(calibration["id"], points, "body");
    return Response::json({{"touch_points", d.store->touch_points(calibration["id"])}});
  });
  d.router.add("DELETE", "/v1/calibrations/{id}/touch-points/{index}", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    int index = -1;
    try {
      std::size_t used = 0;
      index = std::stoi(request.param("index"), &used);
      if (used != request.param("index").size()) index = -1;
    } catch (const std::exception&) {
      index = -1;
    }
    if (index < 0)
      throw ApiError(400, "invalid_parameter", "the index must be a non-negative integer", "index",
                     "e.g. DELETE .../touch-points/4");
    if (!d.store->delete_touch_point(calibration["id"], index))
      throw ApiError(404, "touch_point_not_found",
                     "no touch point for circle " + std::to_string(index), "index",
                     "GET .../touch-points lists them");
    Response r;
    r.status = 204;
    return r;
  });
}

}  // namespace handeye::server
