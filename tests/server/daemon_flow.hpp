#pragma once
// Test helpers for flows through a running daemon (Catch2 assertions inside): problem
// responses, a calibration of the simulated rig through the API, and the check against the
// simulator's ground truth (the 2 mm / 0.2 deg).
#include <catch2/catch.hpp>
#include <string>

#include "server/daemon_process.hpp"
#include "support/skip.hpp"

#define REQUIRE_DAEMON_BUILT()                                       \
  if (!std::filesystem::exists(handeye::test::handeye_executable())) \
  HANDEYE_SKIP("the handeye executable is not built")

namespace handeye::test {

inline void require_problem(const HttpReply& reply, int status, const std::string& field) {
  INFO(reply.body);
  REQUIRE(reply.status == status);
  CHECK(reply.header("Content-Type") == "application/problem+json");
  const json problem = reply.json_body();
  CHECK(problem["status"] == status);
  CHECK(problem.value("field", "") == field);
  CHECK_FALSE(problem.value("detail", "").empty());
}

// touch_sigma > 0: the calibration states its touches' σ (the joint refinement then runs).
inline json create_sim_calibration(const DaemonProcess& d, bool with_poses,
                                   double touch_sigma = 0.0) {
  const json truth = d.get("/v1/sim/truth").json_body();
  json body = {{"name", "test"},
               {"units", truth["robot_format"]["units"]},
               {"rotation", truth["robot_format"]["rotation"]},
               {"solver", {{"method", "robust"}}}};
  if (with_poses) body["poses"] = truth["taught_poses"];
  if (touch_sigma > 0.0) body["touch_sigma"] = touch_sigma;
  const HttpReply created = d.post("/v1/calibrations", body);
  INFO(created.body);
  REQUIRE(created.status == 201);
  return created.json_body();
}

inline void touch_corners_from_robot(const DaemonProcess& d, const std::string& id) {
  for (const char* corner : {"upper_left", "upper_right", "lower_left", "lower_right"}) {
    const HttpReply moved = d.post("/v1/sim/touch", {{"corner", corner}});
    INFO(moved.body);
    REQUIRE(moved.status == 200);
    const HttpReply touched =
        d.post("/v1/calibrations/" + id + "/touch-points", {{"corner", corner}});
    INFO(touched.body);
    REQUIRE(touched.status == 201);
    CHECK(touched.json_body()["source"] == "robot");
  }
}

inline void check_against_truth(const DaemonProcess& d, const json& result) {
  const json truth = d.get("/v1/sim/truth").json_body();
  double translation = 0, angle = 0;
  handeye::test::transform_difference(result["camera_to_end"]["matrix"],
                                      truth["camera_to_end"]["matrix"], translation, angle);
  INFO("translation error " << translation << " mm, rotation error " << angle << " deg");
  CHECK(translation < 2.0);
  CHECK(angle < 0.2);
}

// The whole daemon-driven calibration: create with the taught poses, run the capture job, touch
// the four corners from the robot, solve (robust), activate. Returns the result document.
inline json calibrate_and_activate(const DaemonProcess& d) {
  const json calibration = create_sim_calibration(d, true);
  const std::string id = calibration["id"];
  const HttpReply started = d.post("/v1/calibrations/" + id + "/start");
  INFO(started.body);
  REQUIRE(started.status == 202);
  const json job = d.wait_job(started.json_body()["id"]);
  INFO(job.dump());
  REQUIRE(job["state"] == "succeeded");
  touch_corners_from_robot(d, id);
  const HttpReply solved = d.post("/v1/calibrations/" + id + "/solve", {{"method", "robust"}});
  INFO(solved.body);
  REQUIRE(solved.status == 201);
  REQUIRE(d.post("/v1/calibrations/" + id + "/activate").status == 200);
  return solved.json_body();
}

}  // namespace handeye::test
