#include "handeye/drivers/frame_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "handeye/core/depth_cloud.hpp"
#include "handeye/drivers/device_error.hpp"

namespace handeye::drivers {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void io_error(const fs::path& file, const std::string& what) {
  throw DeviceError(DeviceErrorCode::io, file.string() + ": " + what);
}

void write_png(const fs::path& file, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    io_error(file, std::string("cannot write PNG: ") + e.what());
  }
  if (!ok) io_error(file, "cannot write PNG");
}

void write_json(const fs::path& file, const json& doc) {
  std::ofstream out(file);
  out << doc.dump(2) << '\n';
  if (!out) io_error(file, "cannot write");
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) io_error(file, "missing or unreadable");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    io_error(file, std::string("not valid JSON (") + e.what() + ")");
  }
}

cv::Mat read_png(const fs::path& file, int expected_type, const char* expected) {
  if (!fs::exists(file)) io_error(file, "missing");
  cv::Mat image;
  try {
    image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    io_error(file, std::string("not a readable image: ") + e.what());
  }
  if (image.empty()) io_error(file, "not a readable PNG (corrupt or truncated)");
  if (image.type() != expected_type) io_error(file, std::string("must be ") + expected);
  return image;
}

double number_field(const json& doc, const fs::path& file, const char* key) {
  if (!doc.contains(key)) io_error(file, std::string("field '") + key + "' is missing");
  if (!doc[key].is_number()) io_error(file, std::string("field '") + key + "' must be a number");
  const double v = doc[key].get<double>();
  if (!std::isfinite(v)) io_error(file, std::string("field '") + key + "' must be finite");
  return v;
}

std::string string_field(const json& doc, const fs::path& file, const char* key) {
  if (!doc.contains(key) || !doc[key].is_string())
    io_error(file, std::string("field '") + key + "' must be a string");
  return doc[key].get<std::string>();
}

}  // namespace

void write_frame_directory(const fs::path& directory, const Frame& frame,
                           const std::optional<RecordedPose>& pose) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) io_error(directory, "cannot create directory: " + ec.message());
  if (frame.intensity.type() != CV_8UC1 || frame.depth.type() != CV_16UC1)
    throw DeviceError(DeviceErrorCode::invalid_argument,
                      "frame: intensity must be CV_8UC1 and depth CV_16UC1");
  write_png(directory / "intensity.png", frame.intensity);
  write_png(directory / "depth.png", frame.depth);
  if (!frame.color.empty()) {
    if (frame.color.type() != CV_8UC3)
      throw DeviceError(DeviceErrorCode::invalid_argument, "frame: color must be CV_8UC3 BGR");
    write_png(directory / "color.png", frame.color);
  }
  const CameraModel& c = frame.camera;
  write_json(directory / "intrinsics.json", json{{"width", c.width},
                                                 {"height", c.height},
                                                 {"fx", c.fx},
                                                 {"fy", c.fy},
                                                 {"cx", c.cx},
                                                 {"cy", c.cy},
                                                 {"k1", c.k1},
                                                 {"k2", c.k2},
                                                 {"p1", c.p1},
                                                 {"p2", c.p2},
                                                 {"k3", c.k3}});
  write_json(directory / "frame.json", json{{"timestamp_ns", frame.timestamp_ns}});
  if (pose) {
    write_json(directory / "pose.json",
               json{{"pose", pose->pose},
                    {"rotation", std::string(to_string(pose->format.rotation))},
                    {"length_unit", std::string(to_string(pose->format.units.length))},
                    {"angle_unit", std::string(to_string(pose->format.units.angle))}});
  }
}

StoredFrame read_frame_directory(const fs::path& directory) {
  if (!fs::is_directory(directory)) io_error(directory, "not a frame directory");
  StoredFrame out;
  Frame& f = out.frame;

  const fs::path intrinsics = directory / "intrinsics.json";
  const json k = read_json(intrinsics);
  if (!k.is_object()) io_error(intrinsics, "must be a JSON object");
  CameraModel& c = f.camera;
  const double width = number_field(k, intrinsics, "width");
  const double height = number_field(k, intrinsics, "height");
  if (width != std::floor(width) || height != std::floor(height) || width < 1 || height < 1 ||
      width > 16384 || height > 16384)
    io_error(intrinsics, "fields 'width' and 'height' must be whole numbers within 1..16384");
  c.width = static_cast<int>(width);
  c.height = static_cast<int>(height);
  c.fx = number_field(k, intrinsics, "fx");
  c.fy = number_field(k, intrinsics, "fy");
  if (!(c.fx > 0 && c.fy > 0)) io_error(intrinsics, "fields 'fx' and 'fy' must be positive");
  c.cx = number_field(k, intrinsics, "cx");
  c.cy = number_field(k, intrinsics, "cy");
  c.k1 = number_field(k, intrinsics, "k1");
  c.k2 = number_field(k, intrinsics, "k2");
  c.p1 = number_field(k, intrinsics, "p1");
  c.p2 = number_field(k, intrinsics, "p2");
  c.k3 = number_field(k, intrinsics, "k3");

  f.intensity = read_png(directory / "intensity.png", CV_8UC1, "an 8-bit grey PNG");
  f.depth = read_png(directory / "depth.png", CV_16UC1, "a 16-bit grey PNG (mm)");
  for (const auto& [name, m] : {std::pair{"intensity.png", &f.intensity}, {"depth.png", &f.depth}})
    if (m->cols != c.width || m->rows != c.height)
      io_error(directory / name, "size " + std::to_string(m->cols) + "x" + std::to_string(m->rows) +
                                     " differs from intrinsics.json " + std::to_string(c.width) +
                                     "x" + std::to_string(c.height));
  if (fs::exists(directory / "color.png")) {
    f.color = read_png(directory / "color.png", CV_8UC3, "an 8-bit BGR PNG");
    if (f.color.size() != f.depth.size())
      io_error(directory / "color.png", "size differs from depth.png");
  }
  if (fs::exists(directory / "frame.json")) {
    const json meta = read_json(directory / "frame.json");
    if (!meta.is_object() || !meta.contains("timestamp_ns") ||
        !meta["timestamp_ns"].is_number_integer())
      io_error(directory / "frame.json", "field 'timestamp_ns' must be an integer");
    f.timestamp_ns = meta["timestamp_ns"].get<std::int64_t>();
  }
  if (fs::exists(directory / "pose.json")) {
    const fs::path file = directory / "pose.json";
    const json p = read_json(file);
    if (!p.is_object()) io_error(file, "must be a JSON object");
    RecordedPose pose;
    const auto rotation = parse_rotation_convention(string_field(p, file, "rotation"));
    if (!rotation) io_error(file, "field 'rotation' is not a known rotation convention");
    const auto length = parse_length_unit(string_field(p, file, "length_unit"));
    if (!length) io_error(file, "field 'length_unit' must be \"mm\" or \"m\"");
    const auto angle = parse_angle_unit(string_field(p, file, "angle_unit"));
    if (!angle) io_error(file, "field 'angle_unit' must be \"deg\" or \"rad\"");
    pose.format = PoseFormat{*rotation, Units{*length, *angle}};
    if (!p.contains("pose") || !p["pose"].is_array())
      io_error(file, "field 'pose' must be an array");
    for (const auto& v : p["pose"]) {
      if (!v.is_number()) io_error(file, "field 'pose' must hold numbers only");
      pose.pose.push_back(v.get<double>());
    }
    if (pose.pose.size() != pose_size(pose.format.rotation))
      io_error(file, "field 'pose' needs " + std::to_string(pose_size(pose.format.rotation)) +
                         " values for " + std::string(to_string(pose.format.rotation)));
    out.pose = std::move(pose);
  }
  try {
    f.cloud = organized_cloud_from_depth(f.depth, c);
  } catch (const std::exception& e) {
    io_error(directory / "depth.png", e.what());
  }
  return out;
}

std::vector<fs::path> list_frame_directories(const fs::path& directory) {
  if (!fs::is_directory(directory)) io_error(directory, "recording directory does not exist");
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.is_directory() && entry.path().filename().string().rfind("frame_", 0) == 0)
      frames.push_back(entry.path());
  std::sort(frames.begin(), frames.end());
  if (frames.empty()) io_error(directory, "holds no frame_* directories");
  return frames;
}

FrameRecorder::FrameRecorder(fs::path directory) : directory_(std::move(directory)) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) io_error(directory_, "cannot create directory: " + ec.message());
  for (const auto& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.rfind("frame_", 0) == 0) {
      try {
        next_index_ = std::max(next_index_, std::stoi(name.substr(6)) + 1);
      } catch (const std::exception&) {
      }
    }
  }
}

fs::path FrameRecorder::record(const Frame& frame, const std::optional<RecordedPose>& pose) {
  std::lock_guard lock(mutex_);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d", next_index_);
  const fs::path dir = directory_ / name;
  write_frame_directory(dir, frame, pose);
  ++next_index_;
  return dir;
}

}  // namespace handeye::drivers
