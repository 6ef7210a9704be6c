#include "handeye/drivers/replay_camera.hpp"

#include "handeye/drivers/device_error.hpp"

namespace handeye::drivers {

ReplayCamera::ReplayCamera(std::filesystem::path directory, ReplayOptions options)
    : directory_(std::move(directory)), options_(options) {
  frames_ = list_frame_directories(directory_);
  info_.model = "replay";
  info_.serial = directory_.string();
  info_.simulated = false;
  // The first frame tells what the recording's camera was.
  const StoredFrame first = read_frame_directory(frames_.front());
  info_.intrinsics = first.frame.camera;
  info_.has_color = !first.frame.color.empty();
}

void ReplayCamera::open() {
  std::lock_guard lock(mutex_);
  open_ = true;
}

void ReplayCamera::close() {
  std::lock_guard lock(mutex_);
  open_ = false;
}

bool ReplayCamera::is_open() const {
  std::lock_guard lock(mutex_);
  return open_;
}

CameraInfo ReplayCamera::info() const {
  return info_;
}

Frame ReplayCamera::capture() {
  std::lock_guard lock(mutex_);
  if (!open_)
    throw DeviceError(DeviceErrorCode::not_open,
                      "replay camera " + directory_.string() + " is not open: call open() first");
  if (next_ >= frames_.size()) {
    if (!options_.loop)
      throw DeviceError(DeviceErrorCode::end_of_stream, "replay " + directory_.string() + ": all " +
                                                            std::to_string(frames_.size()) +
                                                            " frames played");
    next_ = 0;
  }
  // Advance first: a corrupt frame fails once and the next capture moves on.
  const std::filesystem::path dir = frames_[next_++];
  StoredFrame stored = read_frame_directory(dir);
  last_pose_ = stored.pose;
  return std::move(stored.frame);
}

std::optional<RecordedPose> ReplayCamera::last_pose() const {
  std::lock_guard lock(mutex_);
  return last_pose_;
}

}  // namespace handeye::drivers
