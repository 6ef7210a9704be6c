// Devices: status, connect/disconnect, robot pose/move/stop, camera capture with downloadable
// frames. Every device call runs on a worker thread with the device timeout.
#include <filesystem>

#include "body_fields.hpp"
#include "calibration.hpp"
#include "capture_pipeline.hpp"
#include "daemon.hpp"

namespace handeye::server {

std::string read_frame_file(const std::filesystem::path& path);

namespace {

Json pose_document(const std::vector<double>& pose, const PoseFormat& format) {
  return {{"pose", pose},
          {"rotation", std::string(to_string(format.rotation))},
          {"units",
           {{"length", std::string(to_string(format.units.length))},
            {"angle", std::string(to_string(format.units.angle))}}}};
}

std::string device_param(const Request& request) {
  const std::string device = request.param("device");
  if (device != "camera" && device != "robot")
    throw ApiError(404, "no_such_device", "no device '" + device + "'", "device",
                   "use camera or robot");
  return device;
}

}  // namespace

void add_device_routes(Daemon& d) {
  d.router.add(
      "GET", "/v1/devices",
      [&d](Request&) {
        return Response::json(d.devices->call("devices", [&d] { return d.devices->status(); }));
      },
      true);
  d.router.add(
      "POST", "/v1/devices/{device}/connect",
      [&d](Request& request) {
        const std::string device = device_param(request);
        Devices::Lease lease = d.devices->acquire("request", request.request_id);
        d.devices->call(device, [&d, device] {
          if (device == "camera") {
            d.devices->camera().open();
          } else {
            d.devices->robot().connect();
            d.devices->robot().enable(true);
          }
          return 0;
        });
        return Response::json(d.devices->status()[device]);
      },
      true);
  d.router.add(
      "POST", "/v1/devices/{device}/disconnect",
      [&d](Request& request) {
        const std::string device = device_param(request);
        Devices::Lease lease = d.devices->acquire("request", request.request_id);
        d.devices->call(device, [&d, device] {
          if (device == "camera")
            d.devices->camera().close();
          else
            d.devices->robot().disconnect();
          return 0;
        });
        return Response::json(d.devices->status()[device]);
      },
      true);

  d.router.add(
      "GET", "/v1/robot/pose",
      [&d](Request&) {
        drivers::Robot& robot = d.devices->robot();
        const PoseFormat format = robot.pose_format();
        const auto [end, tcp] = d.devices->call(
            "robot", [&robot] { return std::make_pair(robot.end_pose(), robot.tcp_pose()); });
        return Response::json(
            {{"end_pose", pose_document(end, format)}, {"tcp_pose", pose_document(tcp, format)}});
      },
      true);
  d.router.add(
      "POST", "/v1/robot/move",
      [&d](Request& request) {
        const Json body = request.json_body();
        require_object(body, {"pose", "units", "rotation"});
        drivers::Robot& robot = d.devices->robot();
        PoseFormat format = robot.pose_format();
        if (body.contains("units") || body.contains("rotation")) {
          // A pose in another format: read it through the calibration validator's rules.
          Json probe = {{"units", body.value("units", Json::object())},
                        {"rotation", body.value("rotation", Json())},
                        {"poses", Json::array({body.value("pose", Json())})}};
          const Json checked = make_calibration(probe, BoardSpec{});
          format = calibration_format(checked);
        }
        if (!body.contains("pose"))
          throw ApiError(400, "missing_field", "the target pose is required", "pose",
                         "add \"pose\": the end (flange) pose, in the robot's format unless "
                         "units/rotation say otherwise");
        const std::vector<double> pose =
            numbers_at(body["pose"], pose_size(format.rotation), "pose");
        const std::vector<double> target =
            transform_to_pose(pose_to_transform(pose, format), robot.pose_format());
        Devices::Lease lease = d.devices->acquire("request", request.request_id);
        drivers::MoveOptions options;
        options.timeout = d.devices->timeout();
        try {
          robot.move_to(target, options);
        } catch (const drivers::DeviceError& e) {
          throw device_api_error(e, "robot");
        }
        return Response::json({{"end_pose", pose_document(robot.end_pose(), robot.pose_format())}});
      },
      true);
  // Stop needs no lease: it must work while a job holds the robot.
  d.router.add(
      "POST", "/v1/robot/stop",
      [&d](Request&) {
        d.devices->robot().stop();
        return Response::json({{"stopped", true}, {"holder", d.devices->holder()}});
      },
      true);

  d.router.add(
      "POST", "/v1/camera/capture",
      [&d](Request& request) {
        Json body = request.body.empty() ? Json::object() : request.json_body();
        require_object(body, {"calibration_id"});
        BoardSpec board = d.simulation && d.simulation->scene.board
                              ? d.simulation->scene.board->spec
                              : BoardSpec{};
        if (auto id = optional_string(body, "calibration_id")) {
          try {
            board = calibration_board(require_calibration(*d.store, *id));
          } catch (ApiError& e) {
            e.field = "calibration_id";
            throw;
          }
        }
        Devices::Lease lease = d.devices->acquire("request", request.request_id);
        // The robot pose goes with the frame when the robot is connected (a recording in the
        // replay format that POST /v1/localize {"frame_id"} can use later).
        drivers::Robot& robot = d.devices->robot();
        std::optional<drivers::RecordedPose> pose;
        if (robot.state().connected)
          pose = d.devices->call("robot", [&robot] {
            return drivers::RecordedPose{robot.end_pose(), robot.pose_format()};
          });
        const Shot shot = take_shot(d, board);
        const std::string frame_id = new_id("frm_");
        const std::filesystem::path dir =
            std::filesystem::path(d.config.data_dir) / "snapshots" / frame_id;
        store_frame_files(dir, shot.frame, shot.detection.overlay, pose);
        const std::string base = "/v1/camera/frames/" + frame_id + "/";
        Json files = {{"intensity", base + "intensity.png"},
                      {"depth", base + "depth.png"},
                      {"overlay", base + "overlay.png"}};
        if (!shot.frame.color.empty()) files["color"] = base + "color.png";
        return Response::json({{"frame_id", frame_id},
                               {"timestamp_ns", shot.frame.timestamp_ns},
                               {"pose", pose ? pose_document(pose->pose, pose->format) : Json()},
                               {"detection", shot.detection.summary},
                               {"files", files}},
                              201);
      },
      true);
  d.router.add("GET", "/v1/camera/frames/{frame_id}/{file}", [&d](Request& request) {
    const std::string frame_id = request.param("frame_id");
    const std::string file = request.param("file");
    const bool safe_id =
        frame_id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
    if (!safe_id || (file != "intensity.png" && file != "depth.png" && file != "overlay.png" &&
                     file != "color.png"))
      throw ApiError(404, "no_such_file", "no frame file " + frame_id + "/" + file, "file",
                     "use the URLs POST /v1/camera/capture returned");
    const std::filesystem::path root =
        std::filesystem::path(d.config.data_dir) / "snapshots" / frame_id;
    if (!std::filesystem::exists(root))
      throw ApiError(404, "frame_not_found", "no frame '" + frame_id + "'", "frame_id",
                     "POST /v1/camera/capture first");
    for (const auto& entry : std::filesystem::directory_iterator(root))
      if (entry.is_directory() && std::filesystem::exists(entry.path() / file))
        return Response::bytes(read_frame_file(entry.path() / file), "image/png");
    throw ApiError(404, "no_such_file", "the frame has no " + file, "file", "");
  });
}

}  // namespace handeye::server
