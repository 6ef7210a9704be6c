#include "handeye/drivers/simulated_robot.hpp"

#include <cmath>
#include <sstream>

#include "handeye/drivers/device_error.hpp"

namespace handeye::drivers {
namespace {

std::string mm(double v) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << v << " mm";
  return s.str();
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double f) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = (1 - f) * a.translation() + f * b.translation();
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  out.linear() = qa.slerp(f, qb).normalized().toRotationMatrix();
  return out;
}

}  // namespace

SimulatedRobot::SimulatedRobot(SimulatedRobotConfig config)
    : config_(std::move(config)),
      end_to_base_(config_.home_end_to_base),
      touch_rng_(config_.touch.seed) {
  auto bad = [](const std::string& m) { throw DeviceError(DeviceErrorCode::invalid_argument, m); };
  if (!(std::isfinite(config_.linear_speed_mm_s) && config_.linear_speed_mm_s >= 0))
    bad("linear_speed_mm_s: must be zero (instant) or a positive number");
  if (!(std::isfinite(config_.angular_speed_deg_s) && config_.angular_speed_deg_s >= 0))
    bad("angular_speed_deg_s: must be zero (instant) or a positive number");
  if (!(config_.reach_min_mm >= 0 && config_.reach_max_mm > config_.reach_min_mm &&
        std::isfinite(config_.reach_max_mm)))
    bad("reach_min_mm/reach_max_mm: need 0 <= reach_min_mm < reach_max_mm");
  if (!config_.reach_center_mm.allFinite()) bad("reach_center_mm: must be finite");
  if (!config_.tcp_offset.matrix().allFinite()) bad("tcp_offset: must be finite");
  if (!config_.home_end_to_base.matrix().allFinite()) bad("home_end_to_base: must be finite");
  if (!(std::isfinite(config_.touch.sigma_mm) && config_.touch.sigma_mm >= 0))
    bad("touch.sigma_mm: must be zero or positive");
  for (const auto& [k, e] : config_.touch.gross_mm)
    if (!e.allFinite()) bad("touch.gross_mm[" + std::to_string(k) + "]: must be finite");
  if (!reachable(config_.home_end_to_base))
    bad("home_end_to_base: outside the reach shell " + mm(config_.reach_min_mm) + " .. " +
        mm(config_.reach_max_mm) + " around the shoulder");
}

SimulatedRobot::~SimulatedRobot() {
  stop();
}

RobotInfo SimulatedRobot::info() const {
  return {config_.model, config_.serial, true, config_.touch.sigma_mm};
}

void SimulatedRobot::connect() {
  std::lock_guard lock(mutex_);
  if (!homed_) {
    end_to_base_ = config_.home_end_to_base;
    homed_ = true;
  }
  connected_ = true;
  enabled_ = true;
  error_.clear();
}

void SimulatedRobot::disconnect() {
  {
    std::lock_guard lock(mutex_);
    ++stop_generation_;
    connected_ = false;
    enabled_ = false;
  }
  wake_.notify_all();
}

void SimulatedRobot::enable(bool on) {
  std::lock_guard lock(mutex_);
  if (!connected_)
    throw DeviceError(DeviceErrorCode::not_open,
                      "robot " + config_.serial + " is not connected: call connect() first");
  enabled_ = on;
  if (!on) ++stop_generation_;
  wake_.notify_all();
}

RobotState SimulatedRobot::state() const {
  std::lock_guard lock(mutex_);
  return {connected_, enabled_, moving_, error_};
}

void SimulatedRobot::require_ready_locked() const {
  if (!connected_) {
    if (!error_.empty())
      throw DeviceError(DeviceErrorCode::disconnected,
                        "robot " + config_.serial + ": " + error_ + "; reconnect to continue");
    throw DeviceError(DeviceErrorCode::not_open,
                      "robot " + config_.serial + " is not connected: call connect() first");
  }
}

std::vector<double> SimulatedRobot::end_pose() const {
  std::lock_guard lock(mutex_);
  require_ready_locked();
  return transform_to_pose(end_to_base_, config_.format);
}

std::vector<double> SimulatedRobot::tcp_pose() const {
  std::lock_guard lock(mutex_);
  require_ready_locked();
  return transform_to_pose(end_to_base_ * config_.tcp_offset, config_.format);
}

Eigen::Isometry3d SimulatedRobot::end_to_base_now() const {
  std::lock_guard lock(mutex_);
  return end_to_base_;
}

bool SimulatedRobot::reachable(const Eigen::Isometry3d& end_to_base) const {
  const double r = (end_to_base.translation() - config_.reach_center_mm).norm();
  return r >= config_.reach_min_mm && r <= config_.reach_max_mm;
}

void SimulatedRobot::move_to(std::span<const double> pose, const MoveOptions& options) {
  const std::size_t n = pose_size(config_.format.rotation);
  if (pose.size() != n)
    throw DeviceError(DeviceErrorCode::invalid_argument,
                      "pose: expected " + std::to_string(n) + " values for rotation convention " +
                          std::string(to_string(config_.format.rotation)) + ", got " +
                          std::to_string(pose.size()));
  for (std::size_t i = 0; i < pose.size(); ++i)
    if (!std::isfinite(pose[i]))
      throw DeviceError(DeviceErrorCode::invalid_argument,
                        "pose[" + std::to_string(i) + "]: must be a finite number");
  if (options.timeout.count() <= 0)
    throw DeviceError(DeviceErrorCode::invalid_argument, "timeout: must be positive");
  const Eigen::Isometry3d target = pose_to_transform(pose, config_.format);

  std::unique_lock lock(mutex_);
  require_ready_locked();
  if (!enabled_)
    throw DeviceError(DeviceErrorCode::not_enabled,
                      "robot " + config_.serial + ": drives are not enabled; enable them first");
  if (moving_)
    throw DeviceError(DeviceErrorCode::busy,
                      "robot " + config_.serial + ": another move is in progress");
  if (!reachable(target)) {
    const double r = (target.translation() - config_.reach_center_mm).norm();
    throw DeviceError(DeviceErrorCode::unreachable_pose,
                      "pose: flange position is " + mm(r) + " from the shoulder, outside the " +
                          "reach " + mm(config_.reach_min_mm) + " .. " + mm(config_.reach_max_mm));
  }

  const Eigen::Isometry3d start = end_to_base_;
  const double distance = (target.translation() - start.translation()).norm();
  const double angle_deg = rotation_angle_between(start.linear(), target.linear()) * 180 / M_PI;
  double seconds = 0;
  if (config_.linear_speed_mm_s > 0)
    seconds = std::max(seconds, distance / config_.linear_speed_mm_s);
  if (config_.angular_speed_deg_s > 0)
    seconds = std::max(seconds, angle_deg / config_.angular_speed_deg_s);
  std::optional<RobotFault> fault;
  if (pending_fault_ && *pending_fault_ != RobotFault::disconnect_now) {
    fault = pending_fault_;
    pending_fault_.reset();
  }

  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::uint64_t generation = stop_generation_;
  moving_ = true;
  error_.clear();
  auto fail = [&](DeviceErrorCode code, const std::string& message) {
    moving_ = false;
    error_ = message;
    throw DeviceError(code, "robot " + config_.serial + ": " + message);
  };
  while (true) {
    const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    double f = seconds > 0 ? std::min(1.0, elapsed / seconds) : 1.0;
    if (fault == RobotFault::stall_next_move) f = 0.0;
    end_to_base_ = interpolate(start, target, f);
    if (!connected_) fail(DeviceErrorCode::disconnected, "disconnected during the move");
    if (fault == RobotFault::disconnect_during_next_move && f >= 0.5) {
      connected_ = false;
      enabled_ = false;
      fail(DeviceErrorCode::disconnected,
           "connection to the controller lost during the move (injected); reconnect");
    }
    if (f >= 1.0) break;
    if (stop_generation_ != generation || !enabled_)
      fail(DeviceErrorCode::cancelled, "move stopped");
    if (options.cancel && options.cancel->cancelled())
      fail(DeviceErrorCode::cancelled, "move cancelled");
    if (elapsed * 1000.0 >= static_cast<double>(options.timeout.count()))
      fail(DeviceErrorCode::timeout,
           "move did not finish within " + std::to_string(options.timeout.count()) + " ms");
    wake_.wait_for(lock, std::chrono::milliseconds(2));
  }
  end_to_base_ = target;
  moving_ = false;
}

void SimulatedRobot::stop() {
  {
    std::lock_guard lock(mutex_);
    ++stop_generation_;
  }
  wake_.notify_all();
}

TouchRecord SimulatedRobot::move_tcp_to_circle(const BoardPlacement& board, int index,
                                               const MoveOptions& options) {
  if (index < 0 || index >= board.spec.circle_count())
    throw DeviceError(DeviceErrorCode::invalid_argument,
                      "index: circle " + std::to_string(index) + " does not exist (board has " +
                          std::to_string(board.spec.circle_count()) + " circles)");
  TouchRecord record;
  record.index = index;
  record.true_center_base_mm = board.circle_center_base(index);
  Eigen::Vector3d error = Eigen::Vector3d::Zero();
  {
    std::lock_guard lock(mutex_);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int k = 0; k < 3; ++k) error[k] = config_.touch.sigma_mm * n(touch_rng_);
  }
  if (auto it = config_.touch.gross_mm.find(index); it != config_.touch.gross_mm.end())
    error += it->second;
  // The needle (TCP z) points into the sheet (board +z), its x along the board's rows.
  Eigen::Isometry3d tcp_to_base = Eigen::Isometry3d::Identity();
  tcp_to_base.linear() = board.board_to_base.linear();
  tcp_to_base.translation() = record.true_center_base_mm + error;
  const Eigen::Isometry3d end_to_base = tcp_to_base * config_.tcp_offset.inverse();
  move_to(transform_to_pose(end_to_base, config_.format), options);
  record.tcp_pose = tcp_pose();
  record.recorded_base_mm = pose_to_transform(record.tcp_pose, config_.format).translation();
  record.injected_error_mm = record.recorded_base_mm - record.true_center_base_mm;
  return record;
}

void SimulatedRobot::inject_fault(RobotFault fault) {
  {
    std::lock_guard lock(mutex_);
    if (fault == RobotFault::disconnect_now) {
      connected_ = false;
      enabled_ = false;
      error_ = "connection to the controller lost (injected)";
      ++stop_generation_;
    } else {
      pending_fault_ = fault;
    }
  }
  wake_.notify_all();
}

}  // namespace handeye::drivers
