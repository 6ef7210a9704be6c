#pragma once
// The on-disk frame format (docs/devices.md): one directory per frame, frame_000000, ... inside a
// recording directory, each holding
//   intensity.png   8-bit grey amplitude image
//   depth.png       16-bit grey, z in mm, 0 = invalid
//   color.png       8-bit BGR, optional
//   intrinsics.json {"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"}
//   frame.json      {"timestamp_ns"}, optional
//   pose.json       {"pose": [...], "rotation": "Rz*Ry*Rx", "length_unit": "mm",
//                    "angle_unit": "deg"}, optional: the robot's end pose at capture
// The cloud is not stored: readers rebuild it from depth + intrinsics (depth_cloud.hpp).
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include "handeye/core/frame.hpp"
#include "handeye/core/pose.hpp"

namespace handeye::drivers {

struct RecordedPose {
  std::vector<double> pose;
  PoseFormat format;
};

struct StoredFrame {
  Frame frame;
  std::optional<RecordedPose> pose;
};

// Writes one frame directory (created, with parents). Throws DeviceError(io) naming the file.
void write_frame_directory(const std::filesystem::path& directory, const Frame& frame,
                           const std::optional<RecordedPose>& pose = std::nullopt);
// Reads one frame directory, cloud rebuilt. Throws DeviceError(io) naming the missing or corrupt
// file and what is wrong with it.
StoredFrame read_frame_directory(const std::filesystem::path& directory);

// Appends frames to a recording directory as frame_000000, frame_000001, ... (continuing after
// the highest one present). Thread-safe.
class FrameRecorder {
 public:
  explicit FrameRecorder(std::filesystem::path directory);
  // Returns the frame directory written.
  std::filesystem::path record(const Frame& frame,
                               const std::optional<RecordedPose>& pose = std::nullopt);
  const std::filesystem::path& directory() const { return directory_; }

 private:
  std::filesystem::path directory_;
  std::mutex mutex_;
  int next_index_ = 0;
};

// The frame directories of a recording, in order (frame_* sorted by name). Throws
// DeviceError(io) when `directory` does not exist or holds none.
std::vector<std::filesystem::path> list_frame_directories(const std::filesystem::path& directory);

}  // namespace handeye::drivers
