#include "handeye/drivers/device_error.hpp"

namespace handeye::drivers {

std::string_view to_string(DeviceErrorCode code) {
  switch (code) {
    case DeviceErrorCode::not_open:
      return "not_open";
    case DeviceErrorCode::disconnected:
      return "disconnected";
    case DeviceErrorCode::timeout:
      return "timeout";
    case DeviceErrorCode::unreachable_pose:
      return "unreachable_pose";
    case DeviceErrorCode::invalid_argument:
      return "invalid_argument";
    case DeviceErrorCode::cancelled:
      return "cancelled";
    case DeviceErrorCode::not_enabled:
      return "not_enabled";
    case DeviceErrorCode::busy:
      return "busy";
    case DeviceErrorCode::end_of_stream:
      return "end_of_stream";
    case DeviceErrorCode::io:
      return "io";
    case DeviceErrorCode::fault:
      return "fault";
  }
  return "fault";
}

DeviceError::DeviceError(DeviceErrorCode code, const std::string& message)
    : std::runtime_error(message), code_(code) {}

}  // namespace handeye::drivers
