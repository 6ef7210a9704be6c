// Simulation-only endpoints (registered only with the simulated rig): the ground truth, the
// operator bringing the TCP onto a board circle, and fault injection for tests.
#include <opencv2/imgcodecs.hpp>

#include "body_fields.hpp"
#include "calibration.hpp"
#include "daemon.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/core/board_layout.hpp"
#include "handeye/core/board_pdf.hpp"
#include "handeye/core/board_raster.hpp"
#include "handeye/core/board_svg.hpp"

namespace handeye::server {
namespace {

Json vector_json(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

int circle_from(const Json& body, const BoardSpec& board) {
  std::optional<int> index = optional_int(body, "index");
  std::optional<std::string> corner = optional_string(body, "corner");
  if (index.has_value() == corner.has_value())
    throw ApiError(400, "missing_field", "name exactly one circle by index or corner", "index",
                   "send {\"index\": k} or {\"corner\": \"upper_left\"}");
  if (corner) {
    auto c = parse_board_corner(*corner);
    if (!c)
      throw ApiError(422, "invalid_value", "unknown corner '" + *corner + "'", "corner",
                     "use upper_left, upper_right, lower_left or lower_right");
    return board.corner_index(*c);
  }
  if (*index < 0 || *index >= board.circle_count())
    throw ApiError(422, "out_of_range", "circle " + std::to_string(*index) + " is not on the board",
                   "index", "use 0.." + std::to_string(board.circle_count() - 1));
  return *index;
}

}  // namespace

void add_sim_routes(Daemon& d) {
  if (!d.simulated()) return;
  d.router.add("GET", "/v1/sim/truth", [&d](Request&) {
    const drivers::SimulationConfig& sim = *d.simulation;
    const Eigen::Isometry3d camera_to_end = d.sim_camera->config().camera_to_end;
    Json truth = {
        {"units", {{"length", "mm"}, {"angle", "deg"}}},
        {"camera_to_end",
         {{"matrix", from_document(api::transform_matrix_to_json(camera_to_end))},
          {"translation", vector_json(camera_to_end.translation())}}},
        {"tcp_to_end",
         {{"matrix", from_document(api::transform_matrix_to_json(d.sim_robot->tcp_offset()))}}}};
    if (sim.scene.board) {
      const drivers::BoardPlacement& board = *sim.scene.board;
      Json centres = Json::array();
      for (int k = 0; k < board.spec.circle_count(); ++k)
        centres.push_back(
            {{"index", k}, {"center_base", vector_json(board.circle_center_base(k))}});
      truth["board"] = {
          {"spec", board_to_json(board.spec)},
          {"board_to_base",
           {{"matrix", from_document(api::transform_matrix_to_json(board.board_to_base))}}},
          {"circles", centres}};
    }
    Json peaches = Json::array();
    for (const drivers::Peach& p : sim.scene.peaches)
      peaches.push_back({{"center_base", vector_json(p.center_base)}, {"radius", p.radius_mm}});
    truth["peaches"] = peaches;
    truth["taught_poses"] = sim.taught_poses;
    // Flange pose (robot format) from which the camera sees the peaches.
    truth["picking_pose"] = sim.picking_pose;
    truth["robot_format"] = {{"rotation", std::string(to_string(sim.robot.format.rotation))},
                             {"units",
                              {{"length", std::string(to_string(sim.robot.format.units.length))},
                               {"angle", std::string(to_string(sim.robot.format.units.angle))}}}};
    return Response::json(truth);
  });

  d.router.add(
      "POST", "/v1/sim/touch",
      [&d](Request& request) {
        const Json body = request.json_body();
        require_object(body, {"index", "corner"});
        const drivers::BoardPlacement& board = *d.simulation->scene.board;
        const int index = circle_from(body, board.spec);
        Devices::Lease lease = d.devices->acquire("request", request.request_id);
        drivers::MoveOptions options;
        options.timeout = d.devices->timeout();
        drivers::TouchRecord record;
        try {
          d.sim_robot->connect();
          record = d.sim_robot->move_tcp_to_circle(board, index, options);
        } catch (const drivers::DeviceError& e) {
          throw device_api_error(e, "robot");
        }
        return Response::json({{"index", record.index},
                               {"tcp_pose", record.tcp_pose},
                               {"recorded_base_mm", vector_json(record.recorded_base_mm)},
                               {"true_center_base_mm", vector_json(record.true_center_base_mm)},
                               {"injected_error_mm", vector_json(record.injected_error_mm)}});
      },
      true);

  d.router.add("POST", "/v1/sim/faults", [&d](Request& request) {
    const Json body = request.json_body();
    require_object(body, {"camera", "robot"});
    if (auto camera = optional_string(body, "camera")) {
      if (*camera != "fail_next")
        throw ApiError(422, "invalid_value", "unknown camera fault '" + *camera + "'", "camera",
                       "use \"fail_next\" (the next capture fails, a drop-out)");
      d.sim_camera->inject_failure(true);
    }
    if (auto robot = optional_string(body, "robot")) {
      if (*robot == "stall_next_move")
        d.sim_robot->inject_fault(drivers::RobotFault::stall_next_move);
      else if (*robot == "disconnect_during_next_move")
        d.sim_robot->inject_fault(drivers::RobotFault::disconnect_during_next_move);
      else if (*robot == "disconnect_now")
        d.sim_robot->inject_fault(drivers::RobotFault::disconnect_now);
      else
        throw ApiError(422, "invalid_value", "unknown robot fault '" + *robot + "'", "robot",
                       "use stall_next_move, disconnect_during_next_move or disconnect_now");
    }
    if (!body.contains("camera") && !body.contains("robot"))
      throw ApiError(400, "missing_field", "name a fault to inject", "camera",
                     "send {\"camera\": \"fail_next\"} or {\"robot\": \"stall_next_move\"}");
    return Response::json({{"injected", body}});
  });
}

void add_board_routes(Daemon& d) {
  auto layout_of = [&d](const Request& request) {
    BoardSpec spec =
        d.simulation && d.simulation->scene.board ? d.simulation->scene.board->spec : BoardSpec{};
    if (auto id = request.query_value("calibration")) {
      try {
        spec = calibration_board(require_calibration(*d.store, *id));
      } catch (ApiError& e) {
        e.field = "calibration";
        throw;
      }
    }
    try {
      return layout_board(spec);
    } catch (const std::invalid_argument& e) {
      throw ApiError(422, "invalid_board", e.what(), "board", "fix the calibration's board spec");
    }
  };
  d.router.add("GET", "/v1/board.svg", [layout_of](Request& request) {
    return Response::bytes(board_svg(layout_of(request)), "image/svg+xml");
  });
  d.router.add("GET", "/v1/board.pdf", [layout_of](Request& request) {
    return Response::bytes(board_pdf(layout_of(request)), "application/pdf");
  });
  d.router.add("GET", "/v1/board.png", [layout_of](Request& request) {
    double dpi = 150.0;
    if (auto v = request.query_value("dpi")) {
      try {
        std::size_t used = 0;
        dpi = std::stod(*v, &used);
        if (used != v->size()) dpi = -1;
      } catch (const std::exception&) {
        dpi = -1;
      }
      if (!(dpi >= 10 && dpi <= 1200))
        throw ApiError(400, "invalid_parameter", "dpi must be a number in [10, 1200]", "dpi",
                       "e.g. ?dpi=300");
    }
    const cv::Mat image = rasterize_board(layout_of(request), dpi);
    std::vector<unsigned char> png;
    cv::imencode(".png", image, png);
    return Response::bytes(std::string(png.begin(), png.end()), "image/png");
  });
}

}  // namespace handeye::server
