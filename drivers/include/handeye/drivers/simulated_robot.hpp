#pragma once
// A simulated 6-axis arm (JAKA Zu 5 by default): exact at the commanded pose (repeatability
// ±0.02 mm is below everything we measure), a reach shell around the shoulder, moves that take
// time (straight line + slerp at the configured speeds), stop and cancellation that act at once,
// fault injection, and touch-point emulation for the calibration's TCP contact step.
#include <Eigen/Geometry>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>

#include "handeye/drivers/robot.hpp"
#include "handeye/drivers/sim_scene.hpp"

namespace handeye::drivers {

// The operator's error when jogging the TCP needle onto a circle's cross: a fresh isotropic
// Gaussian draw per touch plus an optional fixed (gross) vector per circle, both in the base
// frame, mm. The paper's gross-error experiment uses {3, (10, 10, 10)}.
struct TouchError {
  double sigma_mm = 0.3;
  std::map<int, Eigen::Vector3d> gross_mm;
  std::uint64_t seed = 7;
};

struct SimulatedRobotConfig {
  std::string model = "JAKA Zu 5 (simulated)";
  std::string serial = "SIM-ZU5-0001";
  PoseFormat format;  // Rz*Ry*Rx, mm, deg by default (JAKA's TCP/IP convention)
  // TCP in the flange frame (tcp_to_end): the needle tip, mm.
  Eigen::Isometry3d tcp_offset = Eigen::Isometry3d::Identity();
  // Reach: the flange origin must lie in the shell reach_min..reach_max around reach_center.
  Eigen::Vector3d reach_center_mm{0, 0, 120};  // the Zu 5 shoulder axis above the base
  double reach_min_mm = 150.0;
  double reach_max_mm = 954.0;
  // 0 = instant moves. A move lasts max(distance / linear, angle / angular).
  double linear_speed_mm_s = 250.0;
  double angular_speed_deg_s = 60.0;
  Eigen::Isometry3d home_end_to_base = Eigen::Isometry3d::Identity();  // pose after connect()
  TouchError touch;
};

// What one touch recorded: the TCP position the controller reported and what it should be.
struct TouchRecord {
  int index = 0;
  std::vector<double> tcp_pose;         // as tcp_pose() reported it, robot's format
  Eigen::Vector3d recorded_base_mm;     // tcp_pose position in mm
  Eigen::Vector3d true_center_base_mm;  // the circle centre (ground truth)
  Eigen::Vector3d injected_error_mm;    // recorded - true
};

enum class RobotFault {
  stall_next_move,              // the next move never arrives: it ends in timeout
  disconnect_during_next_move,  // the link drops half-way through the next move
  disconnect_now                // the link drops at once
};

class SimulatedRobot final : public Robot {
 public:
  // Throws DeviceError(invalid_argument) for a bad configuration (non-finite, speeds < 0, ...).
  explicit SimulatedRobot(SimulatedRobotConfig config);
  ~SimulatedRobot() override;

  RobotInfo info() const override;
  void connect() override;  // connects and enables, flange at home_end_to_base (first time)
  void disconnect() override;
  void enable(bool on) override;
  RobotState state() const override;
  PoseFormat pose_format() const override { return config_.format; }
  std::vector<double> end_pose() const override;
  std::vector<double> tcp_pose() const override;
  Eigen::Isometry3d tcp_offset() const override { return config_.tcp_offset; }
  void move_to(std::span<const double> end_pose, const MoveOptions& options = {}) override;
  void stop() override;

  // The flange pose right now, also mid-move, whether connected or not (for the simulated
  // camera; a real camera does not ask the robot either).
  Eigen::Isometry3d end_to_base_now() const;
  bool reachable(const Eigen::Isometry3d& end_to_base) const;

  // Touch-point emulation: moves so the TCP (needle along board +z, i.e. into the sheet) sits on
  // circle `index` of `board` plus the TouchError draw, and returns what was recorded. Throws
  // DeviceError(invalid_argument) for a bad index, plus every move_to error.
  TouchRecord move_tcp_to_circle(const BoardPlacement& board, int index,
                                 const MoveOptions& options = {});

  void inject_fault(RobotFault fault);
  const SimulatedRobotConfig& config() const { return config_; }

 private:
  void require_ready_locked() const;
  SimulatedRobotConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Eigen::Isometry3d end_to_base_;
  bool connected_ = false;
  bool enabled_ = false;
  bool moving_ = false;
  bool homed_ = false;
  std::uint64_t stop_generation_ = 0;
  std::string error_;
  std::optional<RobotFault> pending_fault_;
  std::mt19937_64 touch_rng_;
};

}  // namespace handeye::drivers
