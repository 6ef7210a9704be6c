// Recording and replay: identical frames back, clear errors naming the broken file.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "handeye/drivers/device_error.hpp"
#include "handeye/drivers/frame_store.hpp"
#include "handeye/drivers/replay_camera.hpp"
#include "handeye/drivers/simulation.hpp"

using namespace handeye;
using namespace handeye::drivers;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("handeye_drivers_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

bool same_cloud(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u) {
      const cv::Vec3f p = a.at<cv::Vec3f>(v, u), q = b.at<cv::Vec3f>(v, u);
      for (int k = 0; k < 3; ++k)
        if (!(p[k] == q[k] || (std::isnan(p[k]) && std::isnan(q[k])))) return false;
    }
  return true;
}

struct Recorded {
  fs::path dir;
  std::vector<Frame> frames;
  std::vector<RecordedPose> poses;
};

Recorded record_three(const std::string& name) {
  SimulationConfig sim = default_simulation();
  sim.robot.linear_speed_mm_s = 0;
  const SimulatedRig rig = make_simulated_rig(sim);
  rig.robot->connect();
  rig.camera->open();
  Recorded r{fresh_dir(name), {}, {}};
  FrameRecorder recorder(r.dir);
  for (int i = 0; i < 3; ++i) {
    rig.robot->move_to(sim.taught_poses[i]);
    r.frames.push_back(rig.camera->capture());
    r.poses.push_back({rig.robot->end_pose(), rig.robot->pose_format()});
    recorder.record(r.frames.back(), r.poses.back());
  }
  return r;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    CHECK(e.code() == DeviceErrorCode::io);
    return e.what();
  }
  FAIL("no DeviceError thrown");
  return "";
}

}  // namespace

TEST_CASE("record then replay returns identical frames and poses", "[drivers][replay]") {
  const Recorded rec = record_three("roundtrip");
  ReplayCamera replay(rec.dir);
  CHECK(replay.frame_count() == 3);
  CHECK(replay.info().has_color);
  CHECK(replay.info().intrinsics.k1 == rec.frames[0].camera.k1);
  replay.open();
  for (int i = 0; i < 3; ++i) {
    const Frame f = replay.capture();
    const Frame& g = rec.frames[i];
    CHECK(cv::norm(f.intensity, g.intensity, cv::NORM_INF) == 0);
    CHECK(cv::norm(f.depth, g.depth, cv::NORM_INF) == 0);
    CHECK(cv::norm(f.color, g.color, cv::NORM_INF) == 0);
    CHECK(same_cloud(f.cloud, g.cloud));
    CHECK(f.timestamp_ns == g.timestamp_ns);
    for (double CameraModel::*field :
         {&CameraModel::fx, &CameraModel::fy, &CameraModel::cx, &CameraModel::cy, &CameraModel::k1,
          &CameraModel::k2, &CameraModel::p1, &CameraModel::p2, &CameraModel::k3})
      CHECK(f.camera.*field == g.camera.*field);
    const auto pose = replay.last_pose();
    REQUIRE(pose);
    CHECK(pose->format.rotation == rec.poses[i].format.rotation);
    REQUIRE(pose->pose.size() == rec.poses[i].pose.size());
    for (std::size_t k = 0; k < pose->pose.size(); ++k)
      CHECK(pose->pose[k] == Approx(rec.poses[i].pose[k]).margin(1e-12));
  }
  try {
    replay.capture();
    FAIL("no end of stream");
  } catch (const DeviceError& e) {
    CHECK(e.code() == DeviceErrorCode::end_of_stream);
  }
  ReplayCamera looping(rec.dir, ReplayOptions{true});
  looping.open();
  for (int i = 0; i < 4; ++i) looping.capture();
  CHECK(cv::norm(looping.capture().depth, rec.frames[1].depth, cv::NORM_INF) == 0);
  // Recording again continues the numbering.
  FrameRecorder more(rec.dir);
  CHECK(more.record(rec.frames[0]).filename() == "frame_000003");
  fs::remove_all(rec.dir);
}

TEST_CASE("replay errors name the missing or corrupt file", "[drivers][replay]") {
  const Recorded rec = record_three("corrupt");
  const std::vector<fs::path> dirs = list_frame_directories(rec.dir);
  REQUIRE(dirs.size() == 3);

  // A corrupt depth PNG in a later frame fails that capture, naming it; the next one plays.
  std::ofstream(dirs[1] / "depth.png", std::ios::binary | std::ios::trunc) << "not a png";
  ReplayCamera replay(rec.dir);
  replay.open();
  replay.capture();
  const std::string corrupt = error_of([&] { replay.capture(); });
  CHECK(corrupt.find((dirs[1] / "depth.png").string()) != std::string::npos);
  replay.capture();

  // Missing intrinsics.json.
  fs::remove(dirs[2] / "intrinsics.json");
  CHECK(error_of([&] { read_frame_directory(dirs[2]); }).find("intrinsics.json") !=
        std::string::npos);
  // A field missing or of the wrong type is named.
  std::ofstream(dirs[2] / "intrinsics.json") << R"({"width": 640, "height": 480, "fy": 1,
      "cx": 1, "cy": 1, "k1": 0, "k2": 0, "p1": 0, "p2": 0, "k3": 0})";
  CHECK(error_of([&] { read_frame_directory(dirs[2]); }).find("'fx'") != std::string::npos);
  std::ofstream(dirs[2] / "intrinsics.json") << "{ not json";
  CHECK(error_of([&] { read_frame_directory(dirs[2]); }).find("not valid JSON") !=
        std::string::npos);
  // A corrupt first frame fails the constructor.
  std::ofstream(dirs[0] / "intensity.png", std::ios::binary | std::ios::trunc) << "xx";
  CHECK(error_of([&] { ReplayCamera r(rec.dir); }).find("intensity.png") != std::string::npos);
  // pose.json with the wrong number of values for its convention.
  const fs::path posed = fresh_dir("pose");
  write_frame_directory(posed, rec.frames[0], RecordedPose{{1, 2, 3, 4, 5, 6}, PoseFormat{}});
  CHECK(read_frame_directory(posed).pose->pose.size() == 6);
  std::ofstream(posed / "pose.json")
      << R"({"pose": [1, 2, 3], "rotation": "Rz*Ry*Rx", "length_unit": "mm", "angle_unit": "deg"})";
  const std::string bad_pose = error_of([&] { read_frame_directory(posed); });
  CHECK(bad_pose.find("pose.json") != std::string::npos);
  CHECK(bad_pose.find("'pose'") != std::string::npos);
  fs::remove_all(posed);
  // An empty or missing recording directory.
  const fs::path empty = fresh_dir("empty");
  fs::create_directories(empty);
  CHECK(error_of([&] { ReplayCamera r(empty); }).find("no frame_") != std::string::npos);
  CHECK(error_of([&] { ReplayCamera r(empty / "nope"); }).find("does not exist") !=
        std::string::npos);
  fs::remove_all(empty);
  fs::remove_all(rec.dir);
}
