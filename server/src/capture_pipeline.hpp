#pragma once
// One capture of a calibration: camera frame (with the device timeout), board detection, frame
// files written in the replay format (FrameRecorder) and fsynced, then the row committed. Only
// after that does the API acknowledge it, so a crash never loses an acknowledged capture.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "detection.hpp"
#include "handeye/core/frame.hpp"
#include "handeye/core/pose.hpp"
#include "handeye/drivers/cancellation.hpp"
#include "handeye/drivers/frame_store.hpp"

namespace handeye::server {

struct Daemon;

// Frame + detection, no storage (used by the plain camera endpoint too).
struct Shot {
  Frame frame;
  FrameDetection detection;
};
// `cancel` (a job's token) ends the wait for the camera early (ApiError 409 device_cancelled).
Frame capture_frame(Daemon& d, const drivers::CancellationToken* cancel = nullptr);
// The frame with the configured TOF range calibration applied (devices.camera.range_calibration):
// what board detection and peach localization see. The frame itself when none is configured;
// ApiError 422 range_correction_failed when the frame cannot be corrected (no amplitude image).
Frame range_corrected(const Daemon& d, const Frame& frame);
Shot take_shot(Daemon& d, const BoardSpec& board,
               const drivers::CancellationToken* cancel = nullptr);

// Writes the frame (intensity, depth, colour, intrinsics, + pose.json) via the FrameRecorder of
// `directory` in the replay format and `overlay` as overlay.png next to them, fsyncs the files
// and directories; returns the frame directory.
std::filesystem::path store_frame_files(const std::filesystem::path& directory, const Frame& frame,
                                        const cv::Mat& overlay,
                                        const std::optional<drivers::RecordedPose>& pose);

// Captures at `pose` (the robot's end pose in the calibration's format, as the host or the
// robot reported it) and stores the capture. Returns the stored capture record. Throws ApiError
// 422 board_not_found (with the detection) when the board was not seen.
nlohmann::json capture_into_calibration(Daemon& d, const nlohmann::json& calibration,
                                        const std::vector<double>& pose,
                                        const drivers::CancellationToken* cancel = nullptr);

// The API view of a stored capture record.
nlohmann::json capture_view(const nlohmann::json& calibration, const nlohmann::json& record);

}  // namespace handeye::server
