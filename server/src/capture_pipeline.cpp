#include "capture_pipeline.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <utility>
#include <vector>

#include "api_error.hpp"
#include "calibration.hpp"
#include "daemon.hpp"
#include "handeye/api/problem_document.hpp"
#include "handeye/core/depth_cloud.hpp"

namespace handeye::server {
namespace {

void fsync_path(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path.string() + " to fsync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync failed for " + path.string());
}

bool same_camera(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 &&
         a.p2 == b.p2 && a.k3 == b.k3;
}

// The ray table of a camera, built once (an undistortion per pixel) and shared.
cv::Mat rays_of(const CameraModel& camera) {
  static std::mutex mutex;
  static std::vector<std::pair<CameraModel, cv::Mat>> tables;
  std::lock_guard lock(mutex);
  for (const auto& [c, rays] : tables)
    if (same_camera(c, camera)) return rays;
  tables.emplace_back(camera, ray_table(camera));
  return tables.back().second;
}

}  // namespace

Frame range_corrected(const Daemon& d, const Frame& frame) {
  if (!d.config.range_calibration) return frame;
  Frame out = frame;
  out.depth = frame.depth.clone();  // apply() rewrites depth in place
  try {
    d.config.range_calibration->apply(out, rays_of(frame.camera));
  } catch (const std::invalid_argument& e) {
    throw ApiError(422, "range_correction_failed", e.what(), "(frame)",
                   "the range calibration needs the camera's amplitude and depth images");
  }
  return out;
}

Frame capture_frame(Daemon& d, const drivers::CancellationToken* cancel) {
  // The camera by pointer: an abandoned (cancelled) call outlives this frame of the stack.
  drivers::Camera* camera = &d.devices->camera();
  return d.devices->call(
      "camera",
      [camera] {
        camera->open();
        return camera->capture();
      },
      cancel);
}

Shot take_shot(Daemon& d, const BoardSpec& board, const drivers::CancellationToken* cancel) {
  Shot shot;
  shot.frame = capture_frame(d, cancel);
  // Detection and lookup on the range-corrected frame; the stored files stay the camera's.
  shot.detection = detect_frame(range_corrected(d, shot.frame), board);
  return shot;
}

std::filesystem::path store_frame_files(const std::filesystem::path& directory, const Frame& frame,
                                        const cv::Mat& overlay,
                                        const std::optional<drivers::RecordedPose>& pose) {
  drivers::FrameRecorder recorder(directory);
  const std::filesystem::path frame_dir = recorder.record(frame, pose);
  const std::filesystem::path overlay_path = frame_dir / "overlay.png";
  if (!cv::imwrite(overlay_path.string(), overlay))
    throw std::runtime_error("cannot write " + overlay_path.string());
  // Files first, then the directories that name them: after this the capture survives a crash.
  for (const auto& entry : std::filesystem::directory_iterator(frame_dir))
    if (entry.is_regular_file()) fsync_path(entry.path());
  fsync_path(frame_dir);
  fsync_path(directory);
  return frame_dir;
}

nlohmann::json capture_view(const nlohmann::json& calibration, const nlohmann::json& record) {
  const std::string id = record["capture"]["id"];
  const std::string base =
      "/v1/calibrations/" + calibration["id"].get<std::string>() + "/captures/" + id + "/";
  nlohmann::json view = record["capture"];
  view["created_at"] = record.value("created_at", "");
  view["detection"] = record["detection"];
  view["files"] = {{"intensity", base + "intensity.png"},
                   {"depth", base + "depth.png"},
                   {"overlay", base + "overlay.png"}};
  return view;
}

nlohmann::json capture_into_calibration(Daemon& d, const nlohmann::json& calibration,
                                        const std::vector<double>& pose,
                                        const drivers::CancellationToken* cancel) {
  const BoardSpec board = calibration_board(calibration);
  const PoseFormat format = calibration_format(calibration);
  const Shot shot = take_shot(d, board, cancel);
  if (!shot.detection.found || shot.detection.points.size() < 3) {
    ApiError error(422, "board_not_found",
                   shot.detection.found ? "too few circles with a valid depth"
                                        : "the board was not found: " + shot.detection.error,
                   "(camera)", "bring the whole board into view at 0.5-0.9 m and retry");
    error.extra["detection"] = shot.detection.summary;
    throw error;
  }
  const double per_mm = 1.0 / millimetres_per(format.units.length);
  nlohmann::json points = nlohmann::json::array();
  // The problem document's capture points, in the calibration's length unit (the lookup's
  // covariance in its square).
  for (const CapturePoint& p : shot.detection.points)
    points.push_back(nlohmann::json(api::capture_point_to_json(p, per_mm)));
  const std::string calibration_id = calibration["id"];
  const nlohmann::json capture = {{"id", new_id("cap_")}, {"pose", pose}, {"points", points}};
  const std::filesystem::path frame_dir =
      store_frame_files(std::filesystem::path(d.frames_dir()) / calibration_id, shot.frame,
                        shot.detection.overlay, drivers::RecordedPose{pose, format});
  d.store->insert_capture(calibration_id, capture, shot.detection.summary, frame_dir.string());
  return capture_view(calibration, *d.store->capture(calibration_id, capture["id"]));
}

}  // namespace handeye::server
