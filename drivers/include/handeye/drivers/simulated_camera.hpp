#pragma once
// The simulated TuYang TM460-E2: a TofRenderer looking from wherever the (simulated) robot's
// flange is, through the ground-truth camera_to_end. Each capture renders a fresh noise draw.
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "handeye/drivers/camera.hpp"
#include "handeye/drivers/tof_renderer.hpp"

namespace handeye::drivers {

struct SimulatedCameraConfig {
  std::string model = "TuYang TM460-E2 (simulated)";
  std::string serial = "SIM-TM460-0001";
  TofRendererOptions renderer;
  // Ground truth of the hand-eye calibration: the camera frame in the flange frame.
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
};

class SimulatedCamera final : public Camera {
 public:
  // `end_to_base` is asked at every capture (typically SimulatedRobot::end_to_base_now); an empty
  // function means the flange sits at the base origin. Throws DeviceError(invalid_argument).
  SimulatedCamera(SimulatedCameraConfig config, SimScene scene,
                  std::function<Eigen::Isometry3d()> end_to_base = {});

  void open() override;
  void close() override;
  bool is_open() const override;
  CameraInfo info() const override;
  Frame capture() override;

  // The camera pose a capture now would use: end_to_base · camera_to_end.
  Eigen::Isometry3d camera_to_base() const;
  const SimulatedCameraConfig& config() const { return config_; }
  const TofRenderer& renderer() const { return renderer_; }
  // Makes the next open() or capture() fail with DeviceError(io) (fault injection for tests).
  void inject_failure(bool fail_next);

 private:
  SimulatedCameraConfig config_;
  TofRenderer renderer_;
  std::function<Eigen::Isometry3d()> end_to_base_;
  mutable std::mutex mutex_;
  bool open_ = false;
  bool fail_next_ = false;
  std::uint64_t frame_number_ = 0;
};

}  // namespace handeye::drivers
