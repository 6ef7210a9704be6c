// Peach localization through the daemon (issue 6, sections 3-4): calibrate through the API,
// activate, move to the picking pose, POST /v1/localize, and compare the centres with the
// simulator's ground truth (GET /v1/sim/truth "peaches").
#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "server/daemon_flow.hpp"

using handeye::test::DaemonProcess;
using handeye::test::HttpReply;
using handeye::test::require_problem;
using nlohmann::json;

namespace {

Eigen::Vector3d vec(const json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

Eigen::Isometry3d from_rows(const json& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) t.matrix()(i, k) = m[i][k].get<double>();
  return t;
}

// The truth peach whose centre is nearest to `p` (base frame) and that distance.
std::pair<const json*, double> nearest(const json& truth_peaches, const Eigen::Vector3d& p) {
  const json* best = nullptr;
  double distance = 1e300;
  for (const json& t : truth_peaches) {
    const double e = (vec(t["center_base"]) - p).norm();
    if (e < distance) distance = e, best = &t;
  }
  return {best, distance};
}

}  // namespace

TEST_CASE("daemon: localize without an active calibration says how to activate one",
          "[daemon][localize]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  const HttpReply reply = d.post("/v1/localize");
  require_problem(reply, 409, "(active)");
  CHECK(reply.json_body()["code"] == "no_active_calibration");
  CHECK(reply.json_body()["hint"].get<std::string>().find("/activate") != std::string::npos);
  require_problem(d.post("/v1/localize", {{"frame", "x"}}), 400, "frame");
}

TEST_CASE("daemon: calibrate, activate, localize the peaches against the simulator's truth",
          "[daemon][localize]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  const json result = handeye::test::calibrate_and_activate(d);
  handeye::test::check_against_truth(d, result);

  const json truth = d.get("/v1/sim/truth").json_body();
  REQUIRE(truth["peaches"].size() >= 3);
  const HttpReply moved = d.post("/v1/robot/move", {{"pose", truth["picking_pose"]}});
  INFO(moved.body);
  REQUIRE(moved.status == 200);
  const json end_pose = d.get("/v1/robot/pose").json_body()["end_pose"]["pose"];

  const HttpReply localized = d.post("/v1/localize");
  INFO(localized.body.substr(0, 2000));
  REQUIRE(localized.status == 200);
  const json doc = localized.json_body();
  CHECK(doc["success"] == true);
  CHECK(doc["units"]["length"] == "mm");
  CHECK(doc["hand_eye"]["calibration_id"] == d.get("/v1/active").json_body()["calibration_id"]);
  REQUIRE(doc["peaches"].size() >= 3);

  // The true camera pose at capture: the controller's end pose and the true camera_to_end.
  const Eigen::Isometry3d true_camera_to_end = from_rows(truth["camera_to_end"]["matrix"]);
  Eigen::Isometry3d end_to_base = Eigen::Isometry3d::Identity();
  {
    // Rz*Ry*Rx in degrees (the simulated JAKA's format, checked here).
    REQUIRE(truth["robot_format"]["rotation"] == "Rz*Ry*Rx");
    const double deg = M_PI / 180.0;
    end_to_base.linear() =
        (Eigen::AngleAxisd(end_pose[5].get<double>() * deg, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(end_pose[4].get<double>() * deg, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(end_pose[3].get<double>() * deg, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    end_to_base.translation() = vec(end_pose);
  }
  const Eigen::Isometry3d true_camera_to_base = end_to_base * true_camera_to_end;

  std::vector<double> base_errors, camera_errors;
  for (const json& p : doc["peaches"]) {
    INFO(p.dump());
    // The truth peach is the one the segmented surface belongs to (its centroid lies inside
    // that sphere), not whichever is nearest to a possibly poor centre.
    const json* match = nearest(truth["peaches"], vec(p["centroid_base"])).first;
    REQUIRE(match != nullptr);
    const double base_error = (vec(p["center_base"]) - vec((*match)["center_base"])).norm();
    CHECK(p["grasp"]["point_base"] == p["center_base"]);
    // Localization alone: the camera-frame centre against the truth seen by the true camera.
    const double camera_error =
        (vec(p["center_camera"]) - true_camera_to_base.inverse() * vec((*match)["center_base"]))
            .norm();
    const double true_radius = (*match)["radius"].get<double>();
    const double centroid_to_centre =
        (vec(p["centroid_base"]) - vec((*match)["center_base"])).norm();
    bool at_bound = false;
    for (const json& f : p["flags"]) at_bound |= f == "radius_at_bound";
    // A fit is to be trusted when at least half of the peach's disc is seen and the radius is
    // free; the rest (a peach mostly behind leaves) must say so rather than pass silently.
    if (p["visible_fraction"].get<double>() >= 0.5 && !at_bound) {
      // The simulator's default TOF noise gives a median camera-frame error ~0.5 mm on the
      // Table-5 renderer (tests/core); 3 mm bounds single worse peaches at ~0.7 m.
      CHECK(camera_error < 3.0);
      // The base frame adds the calibration's error: 2 mm and 0.2 deg (the bounds,
      // checked above) at the ~0.75 m lever from the flange to the peaches make up to
      // 2 + 750 * 0.2 * pi / 180 = 4.6 mm.
      CHECK(base_error < 3.0 + 4.6);
      CHECK(std::abs(p["radius"].get<double>() - true_radius) < 3.0);
      // The surface centroid sits in front of the centre (toward the camera), not on it.
      CHECK(centroid_to_centre > 0.3 * true_radius);
    } else {
      CHECK(p["occluded"] == true);
      CHECK_FALSE(p["flags"].empty());
    }
    // Either way the points segmented are that peach's: their centroid lies inside its sphere
    // (radius plus 5 mm of range noise and flying pixels).
    CHECK(centroid_to_centre < true_radius + 5.0);
    WARN("peach " << p["id"] << " flags " << p["flags"].dump() << " visible "
                  << p["visible_fraction"] << ": centre error camera " << camera_error
                  << " mm, base " << base_error << " mm; centroid to true centre "
                  << centroid_to_centre << " mm, radius " << p["radius"] << " (true " << true_radius
                  << ")");
    base_errors.push_back(base_error);
    camera_errors.push_back(camera_error);
  }
  std::sort(base_errors.begin(), base_errors.end());
  std::sort(camera_errors.begin(), camera_errors.end());
  WARN("centre errors, median: camera frame " << camera_errors[camera_errors.size() / 2]
                                              << " mm, base frame "
                                              << base_errors[base_errors.size() / 2] << " mm");

  const HttpReply overlay = d.get(doc["files"]["overlay"].get<std::string>());
  CHECK(overlay.status == 200);
  CHECK(overlay.header("Content-Type") == "image/png");
  CHECK(overlay.body.substr(1, 3) == "PNG");

  // The capture was kept in the replay format with its pose: localizing it again by frame_id
  // finds the same peaches. The stored depth is whole millimetres (depth.png), so centres move
  // by a fraction of a millimetre, not more.
  const HttpReply again = d.post("/v1/localize", {{"frame_id", doc["frame_id"]}});
  INFO(again.body.substr(0, 2000));
  REQUIRE(again.status == 200);
  const json redo = again.json_body();
  REQUIRE(redo["peaches"].size() == doc["peaches"].size());
  for (std::size_t i = 0; i < redo["peaches"].size(); ++i)
    CHECK((vec(redo["peaches"][i]["center_base"]) - vec(doc["peaches"][i]["center_base"])).norm() <
          1.0);

  require_problem(d.post("/v1/localize", {{"frame_id", "frm_nothere"}}), 404, "frame_id");
  require_problem(d.get("/v1/localizations/loc_nothere/overlay.png"), 404, "id");
}
