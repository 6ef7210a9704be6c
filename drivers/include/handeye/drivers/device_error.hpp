#pragma once
// Typed device failures. Every driver call that can fail throws DeviceError; the code lets the
// daemon map a failure to a job state or an HTTP status, the message tells a person what to do.
#include <stdexcept>
#include <string>
#include <string_view>

namespace handeye::drivers {

enum class DeviceErrorCode {
  not_open,          // the device was never opened/connected, or was closed
  disconnected,      // the link dropped while in use
  timeout,           // the device did not answer or finish in time
  unreachable_pose,  // the robot cannot reach the commanded pose
  invalid_argument,  // a caller passed a malformed value (wrong pose size, NaN, ...)
  cancelled,         // a cancellation token or stop() ended the operation
  not_enabled,       // the robot is connected but its drives are not enabled
  busy,              // another operation (a move) is in progress
  end_of_stream,     // a replay camera has no more frames
  io,                // a file or socket could not be read or written (the message names it)
  fault              // the device reported an internal error
};

// Stable snake_case names for logs and documents: "not_open", "unreachable_pose", ...
std::string_view to_string(DeviceErrorCode code);

class DeviceError : public std::runtime_error {
 public:
  DeviceError(DeviceErrorCode code, const std::string& message);
  DeviceErrorCode code() const noexcept { return code_; }

 private:
  DeviceErrorCode code_;
};

}  // namespace handeye::drivers
