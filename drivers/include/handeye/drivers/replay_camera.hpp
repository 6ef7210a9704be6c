#pragma once
// A camera that plays back a recording (frame_store.hpp) in order: for tests, offline debugging
// and the CLI. Frames are read at capture(), so a corrupt file fails that capture with
// DeviceError(io) naming it.
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include "handeye/drivers/camera.hpp"
#include "handeye/drivers/frame_store.hpp"

namespace handeye::drivers {

struct ReplayOptions {
  bool loop = false;  // after the last frame start again, instead of end_of_stream
};

class ReplayCamera final : public Camera {
 public:
  // Lists the frames now; throws DeviceError(io) when the directory holds none. The intrinsics
  // reported by info() are those of the first frame.
  explicit ReplayCamera(std::filesystem::path directory, ReplayOptions options = {});

  void open() override;
  void close() override;
  bool is_open() const override;
  CameraInfo info() const override;
  Frame capture() override;

  std::size_t frame_count() const { return frames_.size(); }
  // The robot pose stored with the frame the last capture() returned, if any.
  std::optional<RecordedPose> last_pose() const;

 private:
  std::filesystem::path directory_;
  ReplayOptions options_;
  std::vector<std::filesystem::path> frames_;
  CameraInfo info_;
  mutable std::mutex mutex_;
  bool open_ = false;
  std::size_t next_ = 0;
  std::optional<RecordedPose> last_pose_;
};

}  // namespace handeye::drivers
