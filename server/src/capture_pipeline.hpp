#pragma once
// One capture of a calibration: camera frame (with the device timeout), board detection, frame
// files written in the replay format (FrameRecorder) and fsynced, then the row committed. Only
// after that does the API acknowledge it, so a crash never loses an acknowledged capture.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "detection.hpp"
#include "handeye/core/frame.hpp"
#include "handeye/core/pose.hpp"

namespace handeye::server {

struct Daemon;

// Frame + detection, no storage (used by the plain camera endpoint too).
struct Shot {
  Frame frame;
  FrameDetection detection;
};
Shot take_shot(Daemon& d, const BoardSpec& board);

// Writes intensity/depth (+ pose.json) via the FrameRecorder of `directory` and overlay.png
// next to them, fsyncs the files and directories; returns the frame directory.
std::filesystem::path store_frame_files(const std::filesystem::path& directory, const Shot& shot,
                                        const std::vector<double>* pose, const PoseFormat* format);

// Captures at `pose` (the robot's end pose in the calibration's format, as the host or the
// robot reported it) and stores the capture. Returns the stored capture record. Throws ApiError
// 422 board_not_found (with the detection) when the board was not seen.
nlohmann::json capture_into_calibration(Daemon& d, const nlohmann::json& calibration,
                                        const std::vector<double>& pose);

// The API view of a stored capture record.
nlohmann::json capture_view(const nlohmann::json& calibration, const nlohmann::json& record);

}  // namespace handeye::server
