// Captures of a calibration: the daemon-driven run (POST .../start, a job), the host-driven
// capture (POST .../captures with the pose in the body), listing and the frame files.
#include <fstream>
#include <sstream>
#include <thread>

#include "body_fields.hpp"
#include "calibration.hpp"
#include "capture_pipeline.hpp"
#include "daemon.hpp"
#include "log.hpp"

namespace handeye::server {
namespace {

// `pose` (calibration format) as the robot's own format, for move_to.
std::vector<double> to_robot_pose(const std::vector<double>& pose, const PoseFormat& from,
                                  const PoseFormat& to) {
  Eigen::Isometry3d t = pose_to_transform(pose, from);
  return transform_to_pose(t, to);
}

Json robot_pose_in(const std::vector<double>& robot_pose, const PoseFormat& robot_format,
                   const PoseFormat& format) {
  return to_robot_pose(robot_pose, robot_format, format);
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_frame_file(const std::string& name) {
  return name == "intensity.png" || name == "depth.png" || name == "overlay.png" ||
         name == "color.png";
}

// The capture run of one job: for each taught pose move, settle, capture, detect, store.
// Returns the final state and its error; the caller frees the devices before publishing it.
std::pair<std::string, std::string> run_capture_job(Daemon& d, Job& job, const Json& calibration) {
  const PoseFormat format = calibration_format(calibration);
  drivers::Robot& robot = d.devices->robot();
  const Json poses = calibration["poses"];
  d.devices->call("robot", [&robot] {
    robot.connect();
    robot.enable(true);
    return 0;
  });
  int stored = 0, failed = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (job.cancel_requested()) break;
    const std::vector<double> pose = poses[i].get<std::vector<double>>();
    job.emit("move", {{"pose_index", i}, {"pose", pose}});
    drivers::MoveOptions options;
    options.timeout = d.devices->timeout();
    options.cancel = job.cancel_token();
    const std::vector<double> target = to_robot_pose(pose, format, robot.pose_format());
    try {
      robot.move_to(target, options);
    } catch (const drivers::DeviceError& e) {
      if (e.code() == drivers::DeviceErrorCode::cancelled && job.cancel_requested()) break;
      throw device_api_error(e, "robot");
    }
    // Settling, in slices, so a cancel does not wait for it.
    const auto settled =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(d.config.settle_ms);
    while (std::chrono::steady_clock::now() < settled && !job.cancel_requested())
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          std::chrono::milliseconds(20), settled - std::chrono::steady_clock::now()));
    if (job.cancel_requested()) break;
    // The pose recorded with the capture is the one the controller reports, not the command.
    const Json recorded = robot_pose_in(robot.end_pose(), robot.pose_format(), format);
    try {
      const Json capture = capture_into_calibration(
          d, calibration, recorded.get<std::vector<double>>(), &job.cancel_token());
      ++stored;
      job.emit(
          "capture",
          {{"pose_index", i}, {"capture_id", capture["id"]}, {"points", capture["points"].size()}});
    } catch (const ApiError& e) {
      if (e.code == "device_cancelled" && job.cancel_requested()) break;
      if (e.code != "board_not_found") throw;
      ++failed;
      job.emit("capture_failed",
               {{"pose_index", i}, {"error", e.what()}, {"detection", e.extra["detection"]}});
    }
    job.set_progress(static_cast<int>(i + 1), {{"stored", stored}, {"failed", failed}});
    // One row per step: after a crash the stored job says how far it got.
    d.jobs->persist(job);
  }
  if (job.cancel_requested()) {
    robot.stop();
    return {"cancelled", "cancelled on request; " + std::to_string(stored) + " captures kept"};
  }
  job.emit("done", {{"stored", stored}, {"failed", failed}});
  if (stored == 0) return {"failed", "no pose gave a usable capture"};
  return {"succeeded", ""};
}

}  // namespace

void add_capture_routes(Daemon& d) {
  d.router.add("POST", "/v1/calibrations/{id}/start", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    const std::string id = calibration["id"];
    if (!request.body.empty()) require_object(request.json_body(), {});
    if (calibration["poses"].empty())
      throw ApiError(422, "no_taught_poses", "the calibration has no taught poses", "poses",
                     "create the calibration with \"poses\", or use host-driven captures "
                     "(POST /v1/calibrations/" +
                         id + "/captures)");
    const std::string job_id = new_id("job_");
    auto lease = std::make_shared<Devices::Lease>(d.devices->acquire("job", job_id));
    auto job =
        d.jobs->start(job_id, "calibration-run", id, static_cast<int>(calibration["poses"].size()),
                      [&d, calibration, lease](Job& job) mutable {
                        std::pair<std::string, std::string> outcome;
                        {
                          // The devices are free again before anyone sees the job end.
                          Devices::Lease held = std::move(*lease);
                          try {
                            outcome = run_capture_job(d, job, calibration);
                          } catch (...) {
                            d.devices->robot().stop();
                            throw;
                          }
                        }
                        job.set_state(outcome.first, outcome.second);
                      });
    Response r = Response::json(job->snapshot(), 202);
    r.headers.emplace_back("Location", "/v1/jobs/" + job->id());
    return r;
  });

  d.router.add(
      "POST", "/v1/calibrations/{id}/captures",
      [&d](Request& request) {
        const Json calibration = require_calibration(*d.store, request.param("id"));
        const Json body = request.json_body();
        require_object(body, {"pose"});
        const PoseFormat format = calibration_format(calibration);
        if (!body.contains("pose"))
          throw ApiError(400, "missing_field", "the robot pose at this capture is required", "pose",
                         "add \"pose\": the end (flange) pose in the calibration's format");
        const std::vector<double> pose =
            numbers_at(body["pose"], pose_size(format.rotation), "pose");
        Devices::Lease lease = d.devices->acquire("request", request.request_id);
        Response r = Response::json(capture_into_calibration(d, calibration, pose), 201);
        return r;
      },
      true);

  d.router.add("GET", "/v1/calibrations/{id}/captures", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    Json list = Json::array();
    for (const Json& c : d.store->captures(calibration["id"]))
      list.push_back(capture_view(calibration, c));
    return Response::json({{"captures", list}});
  });

  auto find_capture = [&d](const Json& calibration, const std::string& capture_id) {
    std::optional<Json> record = d.store->capture(calibration["id"], capture_id);
    if (!record)
      throw ApiError(404, "capture_not_found", "no capture '" + capture_id + "'", "capture_id",
                     "GET /v1/calibrations/" + calibration["id"].get<std::string>() + "/captures");
    return *record;
  };
  d.router.add(
      "GET", "/v1/calibrations/{id}/captures/{capture_id}", [&d, find_capture](Request& request) {
        const Json calibration = require_calibration(*d.store, request.param("id"));
        return Response::json(
            capture_view(calibration, find_capture(calibration, request.param("capture_id"))));
      });
  d.router.add("DELETE", "/v1/calibrations/{id}/captures/{capture_id}",
               [&d, find_capture](Request& request) {
                 const Json calibration = require_calibration(*d.store, request.param("id"));
                 find_capture(calibration, request.param("capture_id"));
                 d.store->delete_capture(calibration["id"], request.param("capture_id"));
                 Response r;
                 r.status = 204;
                 return r;
               });
  d.router.add("GET", "/v1/calibrations/{id}/captures/{capture_id}/{file}",
               [&d, find_capture](Request& request) {
                 const Json calibration = require_calibration(*d.store, request.param("id"));
                 const Json record = find_capture(calibration, request.param("capture_id"));
                 const std::string file = request.param("file");
                 if (!is_frame_file(file))
                   throw ApiError(404, "no_such_file", "no frame file '" + file + "'", "file",
                                  "use intensity.png, depth.png or overlay.png");
                 const std::filesystem::path path =
                     std::filesystem::path(record["frame_dir"].get<std::string>()) / file;
                 if (!std::filesystem::exists(path))
                   throw ApiError(404, "no_such_file", "the capture has no " + file, "file", "");
                 return Response::bytes(read_file(path), "image/png");
               });
}

// Used by the camera endpoint too.
std::string read_frame_file(const std::filesystem::path& path) {
  return read_file(path);
}

}  // namespace handeye::server
