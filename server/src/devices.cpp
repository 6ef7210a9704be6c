#include "devices.hpp"

namespace handeye::server {

using drivers::DeviceErrorCode;

ApiError device_api_error(const drivers::DeviceError& error, const std::string& device) {
  const std::string code(drivers::to_string(error.code()));
  const std::string detail = device + ": " + error.what();
  switch (error.code()) {
    case DeviceErrorCode::not_open:
    case DeviceErrorCode::disconnected:
    case DeviceErrorCode::not_enabled:
      return ApiError(503, "device_" + code, detail, device,
                      "POST /v1/devices/" + device + "/connect first");
    case DeviceErrorCode::timeout:
      return ApiError(504, "device_timeout", detail, device, "check the device, then retry");
    case DeviceErrorCode::unreachable_pose:
    case DeviceErrorCode::invalid_argument:
      return ApiError(422, "device_" + code, detail, "pose",
                      "send a pose the robot can reach, in the calibration's pose format");
    case DeviceErrorCode::cancelled:
      return ApiError(409, "device_cancelled", detail, device, "the operation was stopped; retry");
    case DeviceErrorCode::end_of_stream:
      return ApiError(409, "device_end_of_stream", detail, device,
                      "the replay has no more frames; restart the daemon or use the simulator");
    default:
      return ApiError(502, "device_" + code, detail, device, "check the device and its log");
  }
}

Devices::Devices(std::shared_ptr<drivers::Camera> camera, std::shared_ptr<drivers::Robot> robot,
                 std::chrono::milliseconds timeout)
    : camera_(std::move(camera)), robot_(std::move(robot)), timeout_(timeout) {}

bool Devices::simulated() const {
  return camera_->info().simulated && robot_->info().simulated;
}

Devices::Lease& Devices::Lease::operator=(Lease&& other) noexcept {
  if (this != &other) {
    this->~Lease();
    devices_ = std::exchange(other.devices_, nullptr);
  }
  return *this;
}

Devices::Lease::~Lease() {
  if (!devices_) return;
  std::lock_guard lock(devices_->mutex_);
  devices_->holder_.reset();
  devices_ = nullptr;
}

Devices::Lease Devices::acquire(const std::string& kind, const std::string& id) {
  std::lock_guard lock(mutex_);
  if (holder_) {
    ApiError error(
        409, "device_busy", "the devices are in use by " + holder_->first + " " + holder_->second,
        "(devices)",
        holder_->first == "job"
            ? "wait for job " + holder_->second + " or POST /v1/jobs/" + holder_->second + "/cancel"
            : "retry when that request has finished");
    error.extra["holder"] = {{"kind", holder_->first}, {"id", holder_->second}};
    if (holder_->first == "job") error.extra["job_id"] = holder_->second;
    throw error;
  }
  holder_ = std::make_pair(kind, id);
  return Lease(this);
}

void Devices::begin_call() {
  std::lock_guard lock(calls_mutex_);
  ++calls_running_;
}

void Devices::end_call() {
  std::lock_guard lock(calls_mutex_);
  if (--calls_running_ == 0) calls_done_.notify_all();
}

bool Devices::wait_idle(std::chrono::milliseconds limit) {
  std::unique_lock lock(calls_mutex_);
  return calls_done_.wait_for(lock, limit, [this] { return calls_running_ == 0; });
}

nlohmann::json Devices::holder() const {
  std::lock_guard lock(mutex_);
  if (!holder_) return nullptr;
  return {{"kind", holder_->first}, {"id", holder_->second}};
}

nlohmann::json Devices::status() {
  const drivers::CameraInfo camera = camera_->info();
  const drivers::RobotInfo robot = robot_->info();
  const drivers::RobotState state = robot_->state();
  return {{"camera",
           {{"model", camera.model},
            {"serial", camera.serial},
            {"connected", camera_->is_open()},
            {"simulated", camera.simulated},
            {"kind", camera.simulated ? "sim" : "real"},
            {"width", camera.intrinsics.width},
            {"height", camera.intrinsics.height}}},
          {"robot",
           {{"model", robot.model},
            {"serial", robot.serial},
            {"connected", state.connected},
            {"enabled", state.enabled},
            {"moving", state.moving},
            {"error", state.error},
            {"simulated", robot.simulated},
            {"kind", robot.simulated ? "sim" : "real"},
            {"touch_sigma_mm",
             robot.touch_sigma_mm ? nlohmann::json(*robot.touch_sigma_mm) : nlohmann::json()}}},
          {"holder", holder()}};
}

}  // namespace handeye::server
