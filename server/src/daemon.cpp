#include "daemon.hpp"

#include <filesystem>

#include "body_fields.hpp"
#include "handeye/core/color_peach_detector.hpp"
#include "handeye/core/dnn_peach_detector.hpp"
#include "handeye/drivers/replay_camera.hpp"
#include "log.hpp"

namespace handeye::server {
namespace {

double option_number(const Json& options, const char* key, double fallback, const std::string& path,
                     double min, double max) {
  if (!options.contains(key)) return fallback;
  const Json& v = options[key];
  if (!v.is_number()) throw ConfigError(path + key, "must be a number");
  const double x = v.get<double>();
  if (!(x >= min && x <= max))
    throw ConfigError(path + key,
                      "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return x;
}

void reject_unknown_options(const Json& options, const std::string& path,
                            const std::set<std::string>& known) {
  for (auto it = options.begin(); it != options.end(); ++it)
    if (!known.count(it.key()))
      throw ConfigError(path + it.key(), "unknown option (see config/README.md)");
}

}  // namespace

Daemon::Daemon(DaemonConfig cfg) : config(std::move(cfg)) {
  started_at = utc_timestamp();
  store = std::make_unique<Store>(config.data_dir, config.synchronous);
  const int interrupted = store->mark_running_jobs_interrupted();
  if (interrupted > 0)
    log_event(spdlog::level::warn, "jobs interrupted by the last shutdown",
              {{"count", interrupted}});
  jobs = std::make_unique<JobRegistry>(*store);

  drivers::SimulationConfig sim = drivers::default_simulation();
  const Json& robot_options = config.robot.options;
  const std::string rpath = "devices.robot.options.";
  reject_unknown_options(
      robot_options, rpath,
      {"linear_speed_mm_s", "angular_speed_deg_s", "touch_sigma_mm", "touch_seed"});
  sim.robot.linear_speed_mm_s =
      option_number(robot_options, "linear_speed_mm_s", sim.robot.linear_speed_mm_s, rpath, 0, 1e5);
  sim.robot.angular_speed_deg_s = option_number(robot_options, "angular_speed_deg_s",
                                                sim.robot.angular_speed_deg_s, rpath, 0, 1e5);
  sim.robot.touch.sigma_mm =
      option_number(robot_options, "touch_sigma_mm", sim.robot.touch.sigma_mm, rpath, 0, 100);
  sim.robot.touch.seed = static_cast<std::uint64_t>(option_number(
      robot_options, "touch_seed", static_cast<double>(sim.robot.touch.seed), rpath, 0, 1e15));

  drivers::SimulatedRig rig = drivers::make_simulated_rig(sim);
  std::shared_ptr<drivers::Camera> camera;
  const std::string cpath = "devices.camera.options.";
  if (config.camera.type == "replay") {
    reject_unknown_options(config.camera.options, cpath, {"directory", "loop"});
    if (!config.camera.options.contains("directory") ||
        !config.camera.options["directory"].is_string())
      throw ConfigError(cpath + "directory",
                        "a replay camera needs the recording directory (a string)");
    drivers::ReplayOptions replay;
    if (config.camera.options.contains("loop")) {
      if (!config.camera.options["loop"].is_boolean())
        throw ConfigError(cpath + "loop", "must be true or false");
      replay.loop = config.camera.options["loop"].get<bool>();
    }
    try {
      camera = std::make_shared<drivers::ReplayCamera>(
          config.camera.options["directory"].get<std::string>(), replay);
    } catch (const drivers::DeviceError& e) {
      throw ConfigError(cpath + "directory", e.what());
    }
  } else {
    reject_unknown_options(config.camera.options, cpath, {});
    camera = rig.camera;
    simulation = sim;
    sim_camera = rig.camera;
    sim_robot = rig.robot;
  }
  devices = std::make_unique<Devices>(camera, rig.robot,
                                      std::chrono::milliseconds(config.device_timeout_ms));

  if (config.localization.detector == "dnn") {
    DnnPeachDetectorOptions options;
    options.model_path = config.localization.model;
    try {
      peach_detector = std::make_unique<DnnPeachDetector>(options);
    } catch (const std::invalid_argument& e) {
      throw ConfigError("localization.model", e.what());
    }
  } else {
    peach_detector = std::make_unique<ColorPeachDetector>();
  }
}

std::string Daemon::frames_dir() const {
  return (std::filesystem::path(config.data_dir) / "frames").string();
}

void Daemon::add_routes() {
  add_system_routes(*this);
  add_device_routes(*this);
  add_calibration_routes(*this);
  add_capture_routes(*this);
  add_solve_routes(*this);
  add_job_routes(*this);
  add_board_routes(*this);
  add_sim_routes(*this);
  add_localize_routes(*this);
}

void Daemon::shutdown() {
  ready = false;
  jobs->cancel_all_and_join();
  devices->robot().stop();
  // A call a cancelled job abandoned (a render) finishes before the devices go away.
  devices->wait_idle(devices->timeout());
  store->checkpoint();
}

}  // namespace handeye::server
