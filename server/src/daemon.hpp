#pragma once
// Everything `handeye serve` runs: configuration, store, devices, jobs and the route table. The
// routes_*.cpp files each add one group of endpoints to the router.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "config.hpp"
#include "devices.hpp"
#include "handeye/core/peach_detector.hpp"
#include "handeye/drivers/simulation.hpp"
#include "jobs.hpp"
#include "router.hpp"
#include "store.hpp"

namespace handeye::server {

struct Daemon {
  DaemonConfig config;
  std::unique_ptr<Store> store;
  std::unique_ptr<JobRegistry> jobs;
  std::unique_ptr<Devices> devices;
  // The peach detector of /v1/localize (config localization.detector), built at start so a bad
  // model file stops the daemon with a clear error instead of failing the first request.
  std::unique_ptr<PeachDetector> peach_detector;
  // Set when the devices are the simulator: ground truth and fault injection (/v1/sim/).
  std::optional<drivers::SimulationConfig> simulation;
  std::shared_ptr<drivers::SimulatedRobot> sim_robot;
  std::shared_ptr<drivers::SimulatedCamera> sim_camera;
  std::string started_at;
  std::atomic<bool> ready{false};
  Router router;

  // Builds store, devices and jobs from `config` (throws ConfigError / std::runtime_error).
  explicit Daemon(DaemonConfig config);
  // Registers every endpoint.
  void add_routes();
  // Shutdown: cancel jobs, stop the robot, checkpoint the store.
  void shutdown();

  bool simulated() const { return simulation.has_value(); }
  std::string frames_dir() const;
};

void add_system_routes(Daemon& daemon);
void add_device_routes(Daemon& daemon);
void add_calibration_routes(Daemon& daemon);
void add_capture_routes(Daemon& daemon);
void add_touch_point_routes(Daemon& daemon);
void add_solve_routes(Daemon& daemon);
void add_job_routes(Daemon& daemon);
void add_board_routes(Daemon& daemon);
void add_sim_routes(Daemon& daemon);
void add_localize_routes(Daemon& daemon);

}  // namespace handeye::server
