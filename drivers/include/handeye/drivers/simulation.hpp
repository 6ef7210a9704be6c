#pragma once
// The default simulated rig of the paper (section 4.1): a JAKA Zu 5 with a TuYang TM460-E2 on its
// flange, the circle board on the table in front of it, peaches among leaves to one side, eight
// taught calibration poses and a picking pose. Base frame: x forward, y left, z up, table top at
// z = 0, mm. Everything here is ground truth the tests check against.
#include <memory>
#include <vector>

#include "handeye/drivers/simulated_camera.hpp"
#include "handeye/drivers/simulated_robot.hpp"

namespace handeye::drivers {

struct SimulationConfig {
  SimScene scene;  // scene.board is set
  SimulatedCameraConfig camera;
  SimulatedRobotConfig robot;
  // Flange poses (robot.format) from which the camera sees the whole board at 0.5-0.9 m with
  // varied tilts, in capture order.
  std::vector<std::vector<double>> taught_poses;
  // Flange pose (robot.format) from which the camera sees the peaches.
  std::vector<double> picking_pose;
};

SimulationConfig default_simulation();

// The default scene pieces, for tests that assemble their own.
BoardPlacement default_board_placement();
std::vector<Peach> default_peaches();
Eigen::Isometry3d default_camera_to_end();
CameraModel default_tof_camera_model();

struct SimulatedRig {
  std::shared_ptr<SimulatedRobot> robot;
  std::shared_ptr<SimulatedCamera> camera;  // looks through robot->end_to_base_now()
};
SimulatedRig make_simulated_rig(const SimulationConfig& config);

}  // namespace handeye::drivers
