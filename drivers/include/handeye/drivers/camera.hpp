#pragma once
// A depth camera as the daemon sees it. Implementations serialize their own calls with a mutex,
// so open/close/info/capture may be called from any thread (e.g. a job worker), one at a time or
// concurrently; concurrent captures simply queue.
#include <string>

#include "handeye/core/camera_model.hpp"
#include "handeye/core/frame.hpp"

namespace handeye::drivers {

struct CameraInfo {
  std::string model;       // e.g. "TuYang TM460-E2"
  std::string serial;      // e.g. "SIM-TM460-0001"
  CameraModel intrinsics;  // resolution (width, height) and factory intrinsics with distortion
  bool simulated = false;
  bool has_color = false;       // whether Frame::color is filled
  double min_range_mm = 100.0;  // working range; depth outside it is reported invalid (0)
  double max_range_mm = 2400.0;
};

class Camera {
 public:
  virtual ~Camera() = default;

  // Idempotent. Throws DeviceError (io, disconnected, ...) when the device cannot be opened.
  virtual void open() = 0;
  // Idempotent; never throws.
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Valid before open() as well (what the configuration says the camera is).
  virtual CameraInfo info() const = 0;
  // One frame: intensity (CV_8UC1), depth (CV_16UC1, mm, 0 = invalid), organized cloud
  // (CV_32FC3, camera frame, mm, NaN = invalid), color (CV_8UC3 BGR or empty), camera, timestamp.
  // Throws DeviceError: not_open before open(), end_of_stream for an exhausted replay, io, ...
  virtual Frame capture() = 0;
};

}  // namespace handeye::drivers
