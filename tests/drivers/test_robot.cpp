// The simulated arm: moves in time, timeout, cancellation and stop from another thread, reach,
// input checks, fault injection and touch-point error injection.
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "handeye/drivers/device_error.hpp"
#include "handeye/drivers/simulation.hpp"

using namespace handeye;
using namespace handeye::drivers;
using namespace std::chrono_literals;

namespace {

SimulatedRobotConfig robot_config(double speed_mm_s) {
  SimulatedRobotConfig c = default_simulation().robot;
  c.linear_speed_mm_s = speed_mm_s;
  c.angular_speed_deg_s = 0;
  return c;
}

// The home pose moved by `dx` mm along base x.
std::vector<double> shifted_home(const SimulatedRobot& robot, double dx) {
  Eigen::Isometry3d t = robot.config().home_end_to_base;
  t.translation().x() += dx;
  return transform_to_pose(t, robot.pose_format());
}

DeviceErrorCode code_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    return e.code();
  }
  FAIL("no DeviceError thrown");
  return DeviceErrorCode::fault;
}

}  // namespace

TEST_CASE("robot: a move takes distance / speed and passes through the path", "[drivers][robot]") {
  SimulatedRobot robot(robot_config(400.0));
  robot.connect();
  const Eigen::Vector3d start = robot.end_to_base().translation();
  const auto target = shifted_home(robot, 120.0);  // 0.3 s
  std::atomic<double> mid_x{0};
  std::thread watcher([&] {
    std::this_thread::sleep_for(120ms);
    mid_x = robot.end_to_base_now().translation().x();
  });
  const auto t0 = std::chrono::steady_clock::now();
  robot.move_to(target);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  watcher.join();
  CHECK(seconds >= 0.3 - 1e-3);    // never faster than the configured speed
  CHECK(mid_x > start.x() + 1.0);  // on the way, not there yet
  CHECK(mid_x < start.x() + 119.0);
  const Eigen::Isometry3d reached = robot.end_to_base();
  CHECK((reached.translation() - pose_to_transform(target, robot.pose_format()).translation())
            .norm() < 1e-9);
  CHECK_FALSE(robot.state().moving);
}

TEST_CASE("robot: instant moves and pose getters in the configured format", "[drivers][robot]") {
  SimulatedRobotConfig c = robot_config(0.0);
  c.format = PoseFormat{RotationConvention::rotvec, Units{LengthUnit::metre, AngleUnit::radian}};
  SimulatedRobot robot(c);
  robot.connect();
  const auto target = shifted_home(robot, -50.0);
  robot.move_to(target);
  const auto pose = robot.end_pose();
  REQUIRE(pose.size() == 6);
  for (std::size_t i = 0; i < 6; ++i) CHECK(pose[i] == Approx(target[i]).margin(1e-9));
  // TCP = end_to_base · tcp_offset.
  const Eigen::Isometry3d tcp = pose_to_transform(robot.tcp_pose(), c.format);
  const Eigen::Isometry3d expected = robot.end_to_base() * c.tcp_offset;
  CHECK((tcp.translation() - expected.translation()).norm() < 1e-9);
  CHECK(tcp.translation().z() < robot.end_to_base().translation().z());  // needle points down
}

TEST_CASE("robot: a move that cannot finish in time ends in timeout", "[drivers][robot]") {
  SimulatedRobot robot(robot_config(20.0));  // 100 mm at 20 mm/s: 5 s
  robot.connect();
  MoveOptions options;
  options.timeout = 80ms;
  CHECK(code_of([&] { robot.move_to(shifted_home(robot, 100.0), options); }) ==
        DeviceErrorCode::timeout);
  CHECK_FALSE(robot.state().moving);
  CHECK_FALSE(robot.state().error.empty());
  // It stopped part way.
  const double x =
      robot.end_to_base().translation().x() - robot.config().home_end_to_base.translation().x();
  CHECK(x > 0.0);
  CHECK(x < 100.0);

  // A stalled controller: even an instant move times out.
  SimulatedRobot stalled(robot_config(0.0));
  stalled.connect();
  stalled.inject_fault(RobotFault::stall_next_move);
  CHECK(code_of([&] { stalled.move_to(shifted_home(stalled, 10.0), options); }) ==
        DeviceErrorCode::timeout);
  stalled.move_to(shifted_home(stalled, 10.0), options);  // the fault was one-shot
}

TEST_CASE("robot: cancellation and stop from another thread end a move at once",
          "[drivers][robot]") {
  SimulatedRobot robot(robot_config(10.0));  // 200 mm: 20 s unless cancelled
  robot.connect();
  MoveOptions options;
  options.cancel = CancellationToken{};
  std::thread canceller([&] {
    std::this_thread::sleep_for(50ms);
    options.cancel->request_cancel();
  });
  CHECK(code_of([&] { robot.move_to(shifted_home(robot, 200.0), options); }) ==
        DeviceErrorCode::cancelled);
  canceller.join();
  CHECK_FALSE(robot.state().moving);

  std::thread stopper([&] {
    while (!robot.state().moving) std::this_thread::sleep_for(1ms);
    robot.stop();
  });
  CHECK(code_of([&] { robot.move_to(shifted_home(robot, -150.0)); }) == DeviceErrorCode::cancelled);
  stopper.join();
  // A stopped robot moves again.
  SimulatedRobot fast(robot_config(0.0));
  fast.connect();
  fast.stop();
  fast.move_to(shifted_home(fast, 10.0));
}

TEST_CASE("robot: unreachable, malformed and premature commands are refused", "[drivers][robot]") {
  SimulatedRobot robot(robot_config(0.0));
  CHECK(code_of([&] { robot.end_pose(); }) == DeviceErrorCode::not_open);
  CHECK(code_of([&] { robot.move_to(shifted_home(robot, 10.0)); }) == DeviceErrorCode::not_open);
  robot.connect();
  try {
    robot.move_to(shifted_home(robot, 1500.0));
    FAIL("no error");
  } catch (const DeviceError& e) {
    CHECK(e.code() == DeviceErrorCode::unreachable_pose);
    CHECK(std::string(e.what()).find("954") != std::string::npos);
  }
  const Eigen::Vector3d before = robot.end_to_base().translation();
  std::vector<double> nan_pose = shifted_home(robot, 0.0);
  nan_pose[4] = std::nan("");
  CHECK(code_of([&] { robot.move_to(nan_pose); }) == DeviceErrorCode::invalid_argument);
  CHECK(code_of([&] {
          robot.move_to(std::vector<double>{1, 2, 3});
        }) == DeviceErrorCode::invalid_argument);
  CHECK((robot.end_to_base().translation() - before).norm() == 0.0);
  robot.enable(false);
  CHECK(code_of([&] { robot.move_to(shifted_home(robot, 10.0)); }) == DeviceErrorCode::not_enabled);
}

TEST_CASE("robot: injected disconnects fail the move and need a reconnect", "[drivers][robot]") {
  SimulatedRobot robot(robot_config(500.0));
  robot.connect();
  robot.inject_fault(RobotFault::disconnect_during_next_move);
  CHECK(code_of([&] { robot.move_to(shifted_home(robot, 100.0)); }) ==
        DeviceErrorCode::disconnected);
  CHECK_FALSE(robot.state().connected);
  CHECK(code_of([&] { robot.end_pose(); }) == DeviceErrorCode::disconnected);
  robot.connect();
  robot.move_to(shifted_home(robot, 100.0));
  robot.inject_fault(RobotFault::disconnect_now);
  CHECK_FALSE(robot.state().connected);
  CHECK(code_of([&] { robot.tcp_pose(); }) == DeviceErrorCode::disconnected);
}

TEST_CASE("touch points: recorded TCP = true centre + injected error", "[drivers][robot]") {
  const SimulationConfig sim = default_simulation();
  const BoardPlacement& board = *sim.scene.board;

  SimulatedRobotConfig exact = sim.robot;
  exact.linear_speed_mm_s = 0;
  exact.touch.sigma_mm = 0;
  exact.touch.gross_mm[3] = Eigen::Vector3d(10, 10, 10);  // the paper's gross error
  SimulatedRobot robot(exact);
  robot.connect();
  for (int k : board.spec.corner_indices()) {
    const TouchRecord r = robot.move_tcp_to_circle(board, k);
    CHECK((r.true_center_base_mm - board.circle_center_base(k)).norm() < 1e-12);
    const Eigen::Vector3d tcp = pose_to_transform(robot.tcp_pose(), exact.format).translation();
    CHECK((tcp - r.recorded_base_mm).norm() < 1e-9);
    const Eigen::Vector3d expected = k == 3 ? Eigen::Vector3d(10, 10, 10) : Eigen::Vector3d::Zero();
    CHECK((r.injected_error_mm - expected).norm() < 1e-9);
  }
  // Index 3 is not a corner of the 4 x 5 board; touch it too.
  CHECK(
      (robot.move_tcp_to_circle(board, 3).injected_error_mm - Eigen::Vector3d(10, 10, 10)).norm() <
      1e-9);

  SimulatedRobotConfig noisy = exact;
  noisy.touch.sigma_mm = 0.5;
  noisy.touch.gross_mm.clear();
  SimulatedRobot operator_robot(noisy);
  operator_robot.connect();
  double sum2 = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const TouchRecord r = operator_robot.move_tcp_to_circle(board, i % board.spec.circle_count());
    sum2 += r.injected_error_mm.squaredNorm();
  }
  CHECK(std::sqrt(sum2 / (3 * n)) == Approx(0.5).epsilon(0.1));
  CHECK(code_of([&] { operator_robot.move_tcp_to_circle(board, 99); }) ==
        DeviceErrorCode::invalid_argument);
}
