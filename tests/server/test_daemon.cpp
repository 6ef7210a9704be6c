// Integration tests of `handeye serve`: the real executable on an ephemeral port, simulated
// devices, a temporary data directory. Expectations are independent of the daemon: the
// simulator's ground truth, a problem built here with a known transform, HTTP semantics.
#include <Eigen/Geometry>
#include <boost/asio/write.hpp>
#include <catch2/catch.hpp>

#include "server/daemon_flow.hpp"

using handeye::test::check_against_truth;
using handeye::test::create_sim_calibration;
using handeye::test::DaemonProcess;
using handeye::test::HttpReply;
using handeye::test::require_problem;
using handeye::test::touch_corners_from_robot;
using nlohmann::json;

namespace {

// A problem with a known camera_to_end: four touch points, n captures from varied poses, exact
// camera points (p_cam = camera_to_end⁻¹ · end_to_base⁻¹ · p_base).
json synthetic_problem(int captures, Eigen::Isometry3d& camera_to_end) {
  camera_to_end = Eigen::Translation3d(30, -45, 80) *
                  Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  const std::vector<Eigen::Vector3d> base = {
      {600, -100, 0}, {600, 100, 0}, {750, -100, 0}, {750, 100, 0}};
  json touch = json::array();
  for (int i = 0; i < 4; ++i)
    touch.push_back({{"index", i}, {"base", {base[i].x(), base[i].y(), base[i].z()}}});
  json caps = json::array();
  for (int c = 0; c < captures; ++c) {
    const double a = 0.25 * std::sin(c * 1.3), b = 0.25 * std::cos(c * 0.7),
                 g = 0.4 * std::sin(c * 2.1);
    // Rz*Ry*Rx in degrees: R = Rz(c)·Ry(b)·Rx(a).
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(g, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(M_PI + b, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    Eigen::Isometry3d end_to_base = Eigen::Isometry3d::Identity();
    end_to_base.linear() = r;
    end_to_base.translation() = Eigen::Vector3d(650 + 20 * c % 60, 10 * c - 20, 550 + 7 * c);
    const Eigen::Vector3d euler = r.eulerAngles(2, 1, 0);  // z, y, x
    const double deg = 180.0 / M_PI;
    json points = json::array();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = camera_to_end.inverse() * (end_to_base.inverse() * base[i]);
      points.push_back({{"index", i}, {"camera", {p.x(), p.y(), p.z()}}});
    }
    caps.push_back(
        {{"id", "c" + std::to_string(c)},
         {"pose",
          {end_to_base.translation().x(), end_to_base.translation().y(),
           end_to_base.translation().z(), euler[2] * deg, euler[1] * deg, euler[0] * deg}},
         {"points", points}});
  }
  return {{"units", {{"length", "mm"}, {"angle", "deg"}}},
          {"rotation", "Rz*Ry*Rx"},
          {"touch_points", touch},
          {"captures", caps},
          {"solver", {{"method", "svd"}}}};
}

json to_matrix(const Eigen::Isometry3d& t) {
  json rows = json::array();
  for (int i = 0; i < 4; ++i) {
    json row = json::array();
    for (int k = 0; k < 4; ++k) row.push_back(t.matrix()(i, k));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("daemon: health, version, request ids and unknown routes", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  const HttpReply health = d.get("/v1/health");
  CHECK(health.status == 200);
  CHECK(health.json_body()["status"] == "ok");
  CHECK(health.header("X-Request-Id").size() == 16);
  const HttpReply echoed = d.request("GET", "/v1/version", "", {{"X-Request-Id", "abc-123"}});
  CHECK(echoed.header("X-Request-Id") == "abc-123");
  CHECK(echoed.json_body()["api"] == "v1");
  CHECK(d.get("/v1/ready").status == 200);
  require_problem(d.get("/v1/nope"), 404, "(path)");
  const HttpReply wrong_method = d.request("DELETE", "/v1/health");
  require_problem(wrong_method, 405, "(method)");
  CHECK(wrong_method.header("Allow") == "GET");
}

TEST_CASE("daemon: stateless solve recovers a known transform", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  Eigen::Isometry3d truth;
  const json problem = synthetic_problem(8, truth);
  const HttpReply reply = d.post("/v1/solve", problem);
  INFO(reply.body);
  REQUIRE(reply.status == 200);
  const json result = reply.json_body();
  CHECK(result["success"] == true);
  double translation = 0, angle = 0;
  handeye::test::transform_difference(result["camera_to_end"]["matrix"], to_matrix(truth),
                                      translation, angle);
  CHECK(translation < 1e-6);
  CHECK(angle < 1e-6);
}

TEST_CASE("daemon: POST /v1/solve tells a malformed text (400) from bad fields (422)", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  Eigen::Isometry3d truth;
  const json problem = synthetic_problem(5, truth);
  const std::string text = problem.dump();
  // The syntax: truncated, a repeated key, a non-finite literal.
  require_problem(d.request("POST", "/v1/solve", text.substr(0, text.size() / 2)), 400, "(body)");
  require_problem(d.request("POST", "/v1/solve", "{\"units\": 1, \"units\": 2}"), 400, "units");
  require_problem(d.request("POST", "/v1/solve", "{\"units\": 1e999}"), 400, "units");
  // The fields, with the path of the first bad one and every error listed.
  json bad = problem;
  bad["captures"][2]["points"][1]["camera"][2] = "far";
  bad["touch_points"][0]["base"] = {1, 2};
  const HttpReply reply = d.post("/v1/solve", bad);
  require_problem(reply, 422, "touch_points[0].base");
  const json errors = reply.json_body()["errors"];
  REQUIRE(errors.size() == 2);
  CHECK(errors[1]["field"] == "captures[2].points[1].camera[2]");
  CHECK(errors[1]["message"] == "expected a number, got a string");
  // Text outside the fast reader's subset (an escape, a non-ASCII description) still solves.
  json described = problem;
  described["description"] =
      "cell \"3\", 20 \xc2\xb0"
      "C";
  const HttpReply solved = d.post("/v1/solve", described);
  INFO(solved.body);
  CHECK(solved.status == 200);
}

TEST_CASE("daemon: bad input is a 4xx problem naming the field", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  require_problem(d.request("POST", "/v1/solve", "{\"units\": "), 400, "(body)");
  require_problem(d.request("POST", "/v1/calibrations", "{nope"), 400, "(body)");
  require_problem(d.request("POST", "/v1/calibrations", "{\"units\": NaN}"), 400, "(body)");
  require_problem(d.post("/v1/calibrations", {{"units", {{"length", "mm"}, {"angle", "deg"}}}}),
                  400, "rotation");
  require_problem(d.post("/v1/calibrations", {{"units", {{"length", "mm"}, {"angle", "deg"}}},
                                              {"rotation", "Rz*Ry*Rx"},
                                              {"poses", {{1, 2, 3}}}}),
                  422, "poses[0]");
  require_problem(d.post("/v1/calibrations", {{"units", {{"length", "mm"}, {"angle", "deg"}}},
                                              {"rotation", "Rz*Ry*Rx"},
                                              {"colour", 1}}),
                  400, "colour");
  require_problem(d.post("/v1/calibrations", {{"units", {{"length", "mm"}, {"angle", "deg"}}},
                                              {"rotation", "Rz*Ry*Rx"},
                                              {"touch_sigma", -0.3}}),
                  422, "touch_sigma");
  require_problem(d.get("/v1/calibrations/cal_missing"), 404, "id");
  require_problem(d.get("/v1/jobs/job_missing"), 404, "id");

  const json calibration = create_sim_calibration(d, false);
  const std::string id = calibration["id"];
  require_problem(d.post("/v1/calibrations/" + id + "/solve", json::object()), 422, "captures");
  require_problem(d.post("/v1/calibrations/" + id + "/solve", {{"method", "magic"}}), 422,
                  "method");
  require_problem(d.post("/v1/calibrations/" + id + "/start", json::object()), 422, "poses");
  require_problem(d.post("/v1/calibrations/" + id + "/touch-points", {{"corner", "middle"}}), 422,
                  "corner");
  require_problem(
      d.post("/v1/calibrations/" + id + "/touch-points", {{"index", 0}, {"base", {1, "x", 3}}}),
      400, "base[1]");
  require_problem(d.post("/v1/calibrations/" + id + "/captures", {{"pose", {1, 2}}}), 422, "pose");
  require_problem(d.post("/v1/calibrations/" + id + "/touch-points",
                         {{"index", 0}, {"base", {1, 2, 3}}, {"sigma", "small"}}),
                  400, "sigma");
  CHECK(d.get("/v1/health").status == 200);  // still alive
}

TEST_CASE("daemon: full simulated calibration within 2 mm and 0.2 deg of the truth", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  // Touches from the robot carry its stated touch σ (the simulator's 0.3 mm): with the plane
  // lookup's covariances the robust method finishes with the joint refinement.
  CHECK(d.get("/v1/devices").json_body()["robot"]["touch_sigma_mm"] == 0.3);
  const json calibration = create_sim_calibration(d, true);
  const std::string id = calibration["id"];
  const HttpReply started = d.post("/v1/calibrations/" + id + "/start");
  INFO(started.body);
  REQUIRE(started.status == 202);
  const std::string job_id = started.json_body()["id"];
  // The event stream ends when the job does and carries every capture.
  const HttpReply events = d.get("/v1/jobs/" + job_id + "/events");
  CHECK(events.header("Content-Type") == "text/event-stream");
  CHECK(events.body.find("event: capture") != std::string::npos);
  CHECK(events.body.find("\"state\":\"succeeded\"") != std::string::npos);
  const json job = d.wait_job(job_id);
  INFO(job.dump());
  REQUIRE(job["state"] == "succeeded");
  const json captures = d.get("/v1/calibrations/" + id + "/captures").json_body()["captures"];
  CHECK(captures.size() >= 6);
  const HttpReply overlay = d.get(captures[0]["files"]["overlay"].get<std::string>());
  CHECK(overlay.status == 200);
  CHECK(overlay.body.substr(1, 3) == "PNG");

  touch_corners_from_robot(d, id);
  const HttpReply solved = d.post("/v1/calibrations/" + id + "/solve", {{"method", "robust"}});
  INFO(solved.body);
  REQUIRE(solved.status == 201);
  check_against_truth(d, solved.json_body());
  const HttpReply activated = d.post("/v1/calibrations/" + id + "/activate");
  REQUIRE(activated.status == 200);
  CHECK(d.get("/v1/active").json_body()["calibration_id"] == id);
  // A second method is kept next to the first.
  REQUIRE(d.post("/v1/calibrations/" + id + "/solve", {{"method", "svd"}}).status == 201);
  CHECK(d.get("/v1/calibrations/" + id + "/results").json_body()["results"].size() == 2);
  // The export is a problem document the stateless endpoint solves the same way.
  const HttpReply exported = d.get("/v1/calibrations/" + id + "/problem");
  REQUIRE(exported.status == 200);
  const json problem = exported.json_body();
  for (const json& t : problem["touch_points"]) CHECK(t["sigma"] == 0.3);
  for (const json& c : problem["captures"])
    for (const json& p : c["points"]) CHECK(p["covariance"].size() == 9);
  const HttpReply again = d.request("POST", "/v1/solve", exported.body);
  REQUIRE(again.status == 200);
  check_against_truth(d, again.json_body());
}

TEST_CASE("daemon: host-driven captures with the pose in the body", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d;
  const json truth = d.get("/v1/sim/truth").json_body();
  // The host states its touches' σ once for the calibration (its points come without one).
  const json calibration = create_sim_calibration(d, false, 0.05);
  const std::string id = calibration["id"];
  REQUIRE(d.post("/v1/devices/robot/connect").status == 200);
  for (const json& pose : truth["taught_poses"]) {
    const HttpReply moved = d.post("/v1/robot/move", {{"pose", pose}});
    INFO(moved.body);
    REQUIRE(moved.status == 200);
    const json reported = d.get("/v1/robot/pose").json_body()["end_pose"]["pose"];
    const HttpReply captured = d.post("/v1/calibrations/" + id + "/captures", {{"pose", reported}});
    INFO(captured.body);
    CHECK(captured.status == 201);
  }
  // Touch points from coordinates: the true circle centres (the host measured them).
  json points = json::array();
  const json circles = truth["board"]["circles"];
  const int rows = truth["board"]["spec"]["rows"], cols = truth["board"]["spec"]["cols"];
  for (int k : {0, cols - 1, (rows - 1) * cols, rows * cols - 1})
    for (const json& c : circles)
      if (c["index"] == k) points.push_back({{"index", k}, {"base", c["center_base"]}});
  REQUIRE(d.request("PUT", "/v1/calibrations/" + id + "/touch-points",
                    json{{"touch_points", points}}.dump())
              .status == 200);
  const json problem = d.get("/v1/calibrations/" + id + "/problem").json_body();
  for (const json& t : problem["touch_points"]) CHECK(t["sigma"] == 0.05);
  const HttpReply solved = d.post("/v1/calibrations/" + id + "/solve");
  INFO(solved.body);
  REQUIRE(solved.status == 201);
  check_against_truth(d, solved.json_body());
}

TEST_CASE("daemon: cancel stops the job and the robot; a busy device is 409", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d(json::parse(
      R"({"devices": {"robot": {"options": {"linear_speed_mm_s": 20, "angular_speed_deg_s": 5}}}})"));
  const json calibration = create_sim_calibration(d, true);
  const std::string id = calibration["id"];
  const HttpReply started = d.post("/v1/calibrations/" + id + "/start");
  REQUIRE(started.status == 202);
  const std::string job_id = started.json_body()["id"];
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const HttpReply busy =
      d.post("/v1/robot/move", {{"pose", d.get("/v1/sim/truth").json_body()["taught_poses"][0]}});
  require_problem(busy, 409, "(devices)");
  CHECK(busy.json_body()["job_id"] == job_id);
  require_problem(d.post("/v1/calibrations/" + id + "/start"), 409, "(devices)");
  const HttpReply cancelled = d.post("/v1/jobs/" + job_id + "/cancel");
  INFO(cancelled.body);
  CHECK(cancelled.status == 202);
  const json job = d.wait_job(job_id, 30);
  CHECK(job["state"] == "cancelled");
  CHECK(d.get("/v1/devices").json_body()["robot"]["moving"] == false);
  CHECK(d.get("/v1/devices").json_body()["holder"].is_null());
}

namespace {

// Sends `head` and then `body` over one connection, all of it before reading (as a naive client
// does), then reads until the server closes. `error` is how the read ended.
std::string raw_exchange(int port, const std::string& head, const std::string& body,
                         boost::system::error_code& error) {
  boost::asio::io_context ioc;
  boost::asio::ip::tcp::socket socket(ioc);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)});
  boost::asio::write(socket, boost::asio::buffer(head));
  boost::system::error_code write_error;
  boost::asio::write(socket, boost::asio::buffer(body), write_error);
  INFO("writing the body: " << write_error.message());
  CHECK_FALSE(write_error);
  std::string reply;
  char buffer[4096];
  for (;;) {
    const std::size_t n = socket.read_some(boost::asio::buffer(buffer), error);
    reply.append(buffer, n);
    if (error) break;
  }
  return reply;
}

}  // namespace

TEST_CASE("daemon: a body over the limit gets 413 and the connection ends without a reset",
          "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d(json::parse(R"({"http": {"body_limit_bytes": 4096}})"));
  const std::string big(300000, ' ');
  SECTION("declared length: refused from the header, the body is drained") {
    boost::system::error_code end;
    const std::string reply =
        raw_exchange(d.port(),
                     "POST /v1/solve HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     "Content-Length: " +
                         std::to_string(big.size()) + "\r\n\r\n",
                     big, end);
    INFO(reply.substr(0, 400));
    CHECK(reply.rfind("HTTP/1.1 413", 0) == 0);
    CHECK(reply.find("application/problem+json") != std::string::npos);
    CHECK(reply.find("\"field\":\"(body)\"") != std::string::npos);
    CHECK(reply.find("Connection: close") != std::string::npos);
    CHECK(end == boost::asio::error::eof);  // an orderly close, not connection_reset
  }
  SECTION("chunked, no declared length: refused once the limit is passed") {
    std::string chunks;
    for (int i = 0; i < 30; ++i) chunks += "2710\r\n" + std::string(10000, ' ') + "\r\n";
    chunks += "0\r\n\r\n";
    boost::system::error_code end;
    const std::string reply =
        raw_exchange(d.port(),
                     "POST /v1/solve HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     "Transfer-Encoding: chunked\r\n\r\n",
                     chunks, end);
    INFO(reply.substr(0, 400));
    CHECK(reply.rfind("HTTP/1.1 413", 0) == 0);
    CHECK(end == boost::asio::error::eof);
  }
  // A body within the limit on the same daemon is answered as usual.
  CHECK(d.get("/v1/health").status == 200);
}

TEST_CASE("daemon: a cancel does not wait for the step in progress", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  // After each move the job settles for 30 s before capturing (a real arm's vibration).
  DaemonProcess d(json::parse(R"({"devices": {"settle_ms": 30000}})"));
  const json calibration = create_sim_calibration(d, true);
  const std::string id = calibration["id"];
  const HttpReply started = d.post("/v1/calibrations/" + id + "/start");
  REQUIRE(started.status == 202);
  const std::string job_id = started.json_body()["id"];
  // Wait for the first move event: the job is then settling.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (d.get("/v1/jobs/" + job_id).json_body()["events"].get<int>() < 2 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto before = std::chrono::steady_clock::now();
  const HttpReply cancelled = d.post("/v1/jobs/" + job_id + "/cancel");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
  INFO(cancelled.body);
  REQUIRE(cancelled.status == 202);
  // The cancel answers once the job has ended; had it waited for the settle, that would be
  // 30 s. Half of that separates the two behaviours whatever the machine's load.
  CHECK(seconds < 15.0);
  CHECK(cancelled.json_body()["state"] == "cancelled");
  CHECK(d.get("/v1/calibrations/" + id + "/captures").json_body()["captures"].empty());
}

TEST_CASE("daemon: bearer token guards mutating endpoints", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  DaemonProcess d(json::object(), {}, {{"HANDEYE_TOKEN", "s3cret"}});
  const json body = {{"units", {{"length", "mm"}, {"angle", "deg"}}}, {"rotation", "Rz*Ry*Rx"}};
  const HttpReply missing = d.post("/v1/calibrations", body);
  require_problem(missing, 401, "Authorization");
  CHECK(missing.header("WWW-Authenticate").find("Bearer") == 0);
  require_problem(d.post("/v1/calibrations", body, {{"Authorization", "Bearer nope"}}), 403,
                  "Authorization");
  CHECK(d.post("/v1/calibrations", body, {{"Authorization", "Bearer s3cret"}}).status == 201);
  CHECK(d.get("/v1/calibrations").status == 200);  // reads stay open
}

TEST_CASE("daemon: kill -9 mid-job loses no acknowledged capture", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  const auto data = handeye::test::make_temp_dir("durable");
  std::string id;
  std::size_t acknowledged = 0;
  {
    DaemonProcess d(
        json::parse(
            R"({"devices": {"robot": {"options": {"linear_speed_mm_s": 300, "angular_speed_deg_s": 60}}}})"),
        data);
    const json calibration = create_sim_calibration(d, true);
    id = calibration["id"];
    REQUIRE(d.post("/v1/calibrations/" + id + "/start").status == 202);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (acknowledged < 2 && std::chrono::steady_clock::now() < deadline) {
      acknowledged = d.get("/v1/calibrations/" + id + "/captures").json_body()["captures"].size();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    REQUIRE(acknowledged >= 2);
    CHECK(d.stop(SIGKILL) == 128 + SIGKILL);
  }
  DaemonProcess restarted(json::object(), data);
  const json captures =
      restarted.get("/v1/calibrations/" + id + "/captures").json_body()["captures"];
  CHECK(captures.size() >= acknowledged);
  for (const json& c : captures)
    CHECK(restarted.get(c["files"]["intensity"].get<std::string>()).status == 200);
  bool interrupted = false;
  // Keep the parsed body alive: a range-for over json_body()["jobs"] would iterate a member of a
  // destroyed temporary.
  const json jobs = restarted.get("/v1/jobs").json_body();
  for (const json& job : jobs["jobs"]) {
    if (job["state"] != "interrupted") continue;
    interrupted = true;
    // Progress is stored as it advances: the kill can fall between a capture's commit and the
    // progress row of its step, so at most that one step is missing.
    INFO(job.dump());
    CHECK(job["progress"]["done"].get<std::size_t>() + 1 >= captures.size());
    CHECK(job["progress"]["done"].get<int>() >= 1);
  }
  CHECK(interrupted);
  touch_corners_from_robot(restarted, id);
  const HttpReply solved = restarted.post("/v1/calibrations/" + id + "/solve", {{"method", "svd"}});
  INFO(solved.body);
  CHECK(solved.status == 201);
  CHECK(restarted.stop(SIGTERM) == 0);
  std::error_code ignored;
  std::filesystem::remove_all(data, ignored);
}

TEST_CASE("daemon: bad configuration exits 2 naming the field", "[daemon]") {
  REQUIRE_DAEMON_BUILT();
  const auto dir = handeye::test::make_temp_dir("config");
  std::ofstream(dir / "bad.json") << R"({"devices": {"timeout_ms": "soon"}})";
  const std::string command = handeye::test::handeye_executable().string() + " serve --config " +
                              (dir / "bad.json").string() + " 2>" + (dir / "err.txt").string();
  const int status = std::system(command.c_str());
  CHECK(WEXITSTATUS(status) == 2);
  std::ifstream in(dir / "err.txt");
  std::stringstream err;
  err << in.rdbuf();
  CHECK(err.str().find("devices.timeout_ms") != std::string::npos);
  std::filesystem::remove_all(dir);
}
