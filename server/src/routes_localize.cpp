// Peach localization (issue 6, docs/localization.md): POST /v1/localize captures now (or reads a
// stored frame), runs the core pipeline with the active hand-eye calibration (camera -> end) and
// the robot pose at capture (end -> base), and answers the localization document; the overlay
// PNG with boxes and ids is kept for download.
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "body_fields.hpp"
#include "calibration.hpp"
#include "capture_pipeline.hpp"
#include "daemon.hpp"
#include "handeye/api/localization_document.hpp"
#include "handeye/core/peach_localization.hpp"
#include "handeye/drivers/frame_store.hpp"

namespace handeye::server {

std::string read_frame_file(const std::filesystem::path& path);

namespace {

struct HandEye {
  std::string calibration_id, result_id;
  PoseFormat format;                // the calibration's: the units and convention of the answer
  Eigen::Isometry3d camera_to_end;  // mm
};

HandEye active_hand_eye(Daemon& d) {
  const std::optional<Json> active = d.store->active();
  if (!active)
    throw ApiError(409, "no_active_calibration",
                   "no hand-eye calibration is active, so camera points cannot be carried to the "
                   "end and base frames",
                   "(active)",
                   "calibrate (examples/calibrate.sh), then POST /v1/calibrations/{id}/activate");
  HandEye h;
  h.calibration_id = (*active)["calibration_id"];
  h.result_id = (*active)["result_id"];
  const std::optional<Json> calibration = d.store->calibration(h.calibration_id);
  const std::optional<Json> result = d.store->result(h.calibration_id, h.result_id);
  if (!calibration || !result)
    throw ApiError(409, "no_active_calibration",
                   "the active calibration " + h.calibration_id + " no longer exists", "(active)",
                   "POST /v1/calibrations/{id}/activate another one");
  h.format = calibration_format(*calibration);
  const api::Parsed<Eigen::Isometry3d> camera_to_end =
      api::camera_to_end_from_result_document(to_document(*result));
  if (!camera_to_end.ok())
    throw ApiError(409, "invalid_active_calibration",
                   "the active result " + h.result_id +
                       " has no usable hand-eye: " + api::format_errors(camera_to_end.errors),
                   "(active)", "activate a successful result of POST /v1/calibrations/{id}/solve");
  h.camera_to_end = *camera_to_end.value;
  return h;
}

bool safe_id(const std::string& id) {
  return !id.empty() &&
         id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
}

// A stored frame directory: a snapshot (frame_id) or a calibration capture.
drivers::StoredFrame stored_frame(Daemon& d, const Json& body) {
  std::filesystem::path directory;
  if (auto frame_id = optional_string(body, "frame_id")) {
    const std::filesystem::path root =
        std::filesystem::path(d.config.data_dir) / "snapshots" / *frame_id;
    if (!safe_id(*frame_id) || !std::filesystem::exists(root))
      throw ApiError(404, "frame_not_found", "no frame '" + *frame_id + "'", "frame_id",
                     "use a frame_id of POST /v1/camera/capture or POST /v1/localize");
    directory = drivers::list_frame_directories(root).front();
  } else {
    const std::string calibration_id = required_string(body, "calibration_id");
    const std::string capture_id = required_string(body, "capture_id");
    require_calibration(*d.store, calibration_id);
    const std::optional<Json> record = d.store->capture(calibration_id, capture_id);
    if (!record)
      throw ApiError(404, "capture_not_found", "no capture '" + capture_id + "'", "capture_id",
                     "GET /v1/calibrations/" + calibration_id + "/captures lists them");
    directory = record->at("frame_dir").get<std::string>();
  }
  try {
    return drivers::read_frame_directory(directory);
  } catch (const drivers::DeviceError& e) {
    throw ApiError(422, "unreadable_frame", e.what(),
                   body.contains("frame_id") ? "frame_id" : "capture_id",
                   "the stored frame files are damaged; capture a new one");
  }
}

}  // namespace

void add_localize_routes(Daemon& d) {
  // One localization at a time: the DNN detector's network is not safe for concurrent use.
  auto busy = std::make_shared<std::mutex>();
  d.router.add(
      "POST", "/v1/localize",
      [&d, busy](Request& request) {
        const Json body = request.body.empty() ? Json::object() : request.json_body();
        require_object(body, {"frame_id", "calibration_id", "capture_id"});
        if (body.contains("frame_id") &&
            (body.contains("calibration_id") || body.contains("capture_id")))
          throw ApiError(400, "conflicting_fields",
                         "name one stored frame: frame_id, or calibration_id with capture_id",
                         "frame_id", "send {} to capture now");
        const HandEye hand_eye = active_hand_eye(d);

        drivers::StoredFrame shot;
        std::string frame_id;
        if (body.empty()) {
          // Capture now, with the pose the controller reports for this very frame.
          Devices::Lease lease = d.devices->acquire("request", request.request_id);
          drivers::Robot& robot = d.devices->robot();
          const auto [pose, format] = d.devices->call(
              "robot", [&robot] { return std::make_pair(robot.end_pose(), robot.pose_format()); });
          shot.frame = capture_frame(d);
          shot.pose = drivers::RecordedPose{pose, format};
          frame_id = new_id("frm_");
        } else {
          shot = stored_frame(d, body);
          frame_id = body.value("frame_id", "");
        }
        if (shot.frame.color.empty())
          throw ApiError(422, "no_color_image",
                         "the frame has no colour image: peaches are detected in colour",
                         body.empty() ? "(camera)" : "(frame)",
                         "use a camera (or recording) that delivers a registered colour image");

        std::optional<Eigen::Isometry3d> end_to_base;
        if (shot.pose) end_to_base = pose_to_transform(shot.pose->pose, shot.pose->format);
        PeachLocalization localization;
        cv::Mat overlay;
        {
          std::lock_guard lock(*busy);
          // The stored frame stays the camera's; localization sees the range-corrected one.
          localization = localize_peaches(range_corrected(d, shot.frame), *d.peach_detector,
                                          hand_eye.camera_to_end, end_to_base);
          overlay = draw_localization_overlay(shot.frame.color, localization, shot.frame.camera);
        }
        // The frame of a capture-now is kept like a snapshot (replay format, with its pose), so
        // the same input can be localized again by frame_id.
        if (body.empty())
          store_frame_files(std::filesystem::path(d.config.data_dir) / "snapshots" / frame_id,
                            shot.frame, overlay, shot.pose);

        std::optional<Eigen::Isometry3d> camera_to_base;
        if (end_to_base) camera_to_base = *end_to_base * hand_eye.camera_to_end;
        Json document =
            from_document(api::localization_to_json(localization, hand_eye.format, camera_to_base));
        if (!localization.success) {
          ApiError error(422, "localization_failed", "peach localization failed", "(frame)",
                         "see the diagnostics");
          for (const Json& diag : document["diagnostics"])
            if (diag.value("severity", "") == "error") {
              error = ApiError(422, diag.value("code", "localization_failed"),
                               diag.value("message", "peach localization failed"),
                               diag.value("field", "(frame)"), "see the diagnostics");
              break;
            }
          error.extra["localization"] = document;
          throw error;
        }
        const std::string id = new_id("loc_");
        const std::filesystem::path dir =
            std::filesystem::path(d.config.data_dir) / "localizations";
        std::filesystem::create_directories(dir);
        std::vector<unsigned char> png;
        if (!cv::imencode(".png", overlay, png))
          throw std::runtime_error("cannot encode the localization overlay");
        std::ofstream(dir / (id + ".png"), std::ios::binary)
            .write(reinterpret_cast<const char*>(png.data()),
                   static_cast<std::streamsize>(png.size()));
        document["id"] = id;
        document["frame_id"] = frame_id.empty() ? Json(nullptr) : Json(frame_id);
        document["hand_eye"] = {{"calibration_id", hand_eye.calibration_id},
                                {"result_id", hand_eye.result_id}};
        document["files"] = {{"overlay", "/v1/localizations/" + id + "/overlay.png"}};
        return Response::json(document);
      },
      true);

  d.router.add("GET", "/v1/localizations/{id}/overlay.png", [&d](Request& request) {
    const std::string id = request.param("id");
    const std::filesystem::path path =
        std::filesystem::path(d.config.data_dir) / "localizations" / (id + ".png");
    if (!safe_id(id) || !std::filesystem::exists(path))
      throw ApiError(404, "localization_not_found", "no localization '" + id + "'", "id",
                     "use the files.overlay URL POST /v1/localize returned");
    return Response::bytes(read_frame_file(path), "image/png");
  });
}

}  // namespace handeye::server
