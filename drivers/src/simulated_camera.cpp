#include "handeye/drivers/simulated_camera.hpp"

#include <chrono>

#include "handeye/drivers/device_error.hpp"

namespace handeye::drivers {

SimulatedCamera::SimulatedCamera(SimulatedCameraConfig config, SimScene scene,
                                 std::function<Eigen::Isometry3d()> end_to_base)
    : config_(std::move(config)),
      renderer_(config_.renderer, std::move(scene)),
      end_to_base_(std::move(end_to_base)) {
  if (!config_.camera_to_end.matrix().allFinite())
    throw DeviceError(DeviceErrorCode::invalid_argument, "camera_to_end: must be finite");
}

void SimulatedCamera::open() {
  std::lock_guard lock(mutex_);
  if (fail_next_) {
    fail_next_ = false;
    throw DeviceError(DeviceErrorCode::io,
                      "simulated camera " + config_.serial + ": injected open failure");
  }
  open_ = true;
}

void SimulatedCamera::close() {
  std::lock_guard lock(mutex_);
  open_ = false;
}

bool SimulatedCamera::is_open() const {
  std::lock_guard lock(mutex_);
  return open_;
}

CameraInfo SimulatedCamera::info() const {
  CameraInfo info;
  info.model = config_.model;
  info.serial = config_.serial;
  info.intrinsics = config_.renderer.camera;
  info.simulated = true;
  info.has_color = config_.renderer.render_color;
  info.min_range_mm = config_.renderer.min_range_mm;
  info.max_range_mm = config_.renderer.max_range_mm;
  return info;
}

Eigen::Isometry3d SimulatedCamera::camera_to_base() const {
  const Eigen::Isometry3d end_to_base =
      end_to_base_ ? end_to_base_() : Eigen::Isometry3d::Identity();
  return end_to_base * config_.camera_to_end;
}

void SimulatedCamera::inject_failure(bool fail_next) {
  std::lock_guard lock(mutex_);
  fail_next_ = fail_next;
}

Frame SimulatedCamera::capture() {
  std::uint64_t number;
  {
    std::lock_guard lock(mutex_);
    if (!open_)
      throw DeviceError(DeviceErrorCode::not_open,
                        "camera " + config_.serial + " is not open: call open() first");
    if (fail_next_) {
      fail_next_ = false;
      throw DeviceError(DeviceErrorCode::io,
                        "camera " + config_.serial + ": injected capture failure");
    }
    number = frame_number_++;
  }
  // The pose is sampled when the exposure starts, as a real camera's trigger would.
  const Eigen::Isometry3d pose = camera_to_base();
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  Frame frame = renderer_.render(pose, number);
  frame.timestamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
  return frame;
}

}  // namespace handeye::drivers
