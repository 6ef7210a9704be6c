#pragma once
// One TOF capture as the drivers deliver it and the vision code consumes it.
#include <cstdint>
#include <opencv2/core.hpp>

#include "handeye/core/camera_model.hpp"

namespace handeye {

struct Frame {
  cv::Mat intensity;  // CV_8UC1, TOF amplitude / IR image
  cv::Mat depth;      // CV_16UC1, z in millimetres along the optical axis, 0 = invalid
  cv::Mat cloud;      // CV_32FC3, organized camera-frame points in mm, NaN where invalid
  cv::Mat color;      // CV_8UC3 BGR registered to the depth image; empty when the camera has none
  CameraModel camera;
  std::int64_t timestamp_ns = 0;  // capture time, nanoseconds since the Unix epoch
};

}  // namespace handeye
