#pragma once
// A 6-axis arm as the daemon sees it. Poses are [x, y, z, rotation...] in the robot's configured
// PoseFormat (pose.hpp); the end pose is the flange frame in the base frame, i.e. end_to_base.
// All methods are thread-safe: move_to blocks its caller while stop(), state() and the pose
// getters stay answerable from other threads.
#include <Eigen/Geometry>
#include <chrono>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "handeye/core/pose.hpp"
#include "handeye/drivers/cancellation.hpp"

namespace handeye::drivers {

struct RobotState {
  bool connected = false;
  bool enabled = false;  // drives powered and enabled, motion allowed
  bool moving = false;
  std::string error;  // last fault in plain language, empty when none
};

struct RobotInfo {
  std::string model;  // e.g. "JAKA Zu 5"
  std::string serial;
  bool simulated = false;
  // 1σ per coordinate of touching a circle centre with the calibrated TCP (mm), when the
  // integration knows it (the simulator's touch model; a real arm's stated figure). Touch points
  // recorded from the robot carry it, so the robust method can weigh them (docs/solver.md).
  std::optional<double> touch_sigma_mm;
};

struct MoveOptions {
  // The move must finish within this time, otherwise the robot stops and move_to throws
  // DeviceError(timeout).
  std::chrono::milliseconds timeout{60000};
  // Polled during the move; when cancelled the robot stops where it is and move_to throws
  // DeviceError(cancelled).
  std::optional<CancellationToken> cancel;
};

class Robot {
 public:
  virtual ~Robot() = default;

  virtual RobotInfo info() const = 0;
  // Idempotent. Throws DeviceError(io/timeout/...) when the controller cannot be reached.
  virtual void connect() = 0;
  // Idempotent; stops any motion first; never throws.
  virtual void disconnect() = 0;
  // Power/enable the drives (true) or disable them (false). Throws DeviceError(not_open).
  virtual void enable(bool on) = 0;
  virtual RobotState state() const = 0;

  // The convention and units of every pose this robot takes and returns.
  virtual PoseFormat pose_format() const = 0;
  // Flange pose in the base frame (end_to_base). Throws DeviceError(not_open/disconnected).
  virtual std::vector<double> end_pose() const = 0;
  // Tool centre point pose in the base frame: end_to_base · tcp_offset.
  virtual std::vector<double> tcp_pose() const = 0;
  // The configured TCP in the flange frame (tcp_to_end), translation in millimetres.
  virtual Eigen::Isometry3d tcp_offset() const = 0;

  // Moves the flange to `end_pose` (pose_format()) and returns once it is there. Throws
  // DeviceError: invalid_argument (size, non-finite), unreachable_pose, not_open, not_enabled,
  // busy (another move runs), timeout, cancelled (token or stop()), disconnected.
  virtual void move_to(std::span<const double> end_pose, const MoveOptions& options = {}) = 0;
  // Halts any motion at once; a blocked move_to returns with DeviceError(cancelled). Never throws.
  virtual void stop() = 0;

  // Convenience: end_pose() as a transform (millimetres).
  Eigen::Isometry3d end_to_base() const { return pose_to_transform(end_pose(), pose_format()); }
};

}  // namespace handeye::drivers
