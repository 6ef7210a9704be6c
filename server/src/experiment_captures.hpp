#pragma once
// `handeye bench`, step 1: what the simulated rig measures in one seeded trial. Renders each pose
// of a pose set with the SimulatedCamera, detects and orders the circles, looks every centre up
// with both lookup methods, and records the touch points through the SimulatedRobot with the
// operator's error. Everything here is measurement plus the ground truth it is scored against;
// no solving.
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "handeye/core/board_detection.hpp"
#include "handeye/core/frame.hpp"
#include "handeye/core/point_lookup.hpp"
#include "handeye/core/range_calibration.hpp"
#include "handeye/drivers/simulation.hpp"

namespace handeye::experiment {

// The lookups compared: the paper's interpolation, the plane, and the plane on the frame after
// the TOF range calibration (range_calibration.hpp) fitted on the same set's own captures.
struct LookupVariant {
  LookupMethod method;
  bool range_corrected;
  const char* name;
};
inline constexpr std::array<LookupVariant, 3> kLookups = {
    {{LookupMethod::interpolate, false, "interpolate"},
     {LookupMethod::plane, false, "plane"},
     {LookupMethod::plane, true, "plane+range"}}};
inline constexpr int kInterpolate = 0, kPlane = 1, kPlaneRange = 2;
inline std::string lookup_name(int lookup) {
  return kLookups[lookup].name;
}

// One rendered pose: the robot pose, the detection and the looked-up centres by board index.
struct CaptureMeasurement {
  std::vector<double> pose;             // end pose, robot format
  Eigen::Isometry3d end_to_base;        // the same, mm (exact: the simulated arm has no error)
  bool found = false;                   // board detected and ordered
  std::string error;                    // why not
  std::vector<Eigen::Vector2d> pixels;  // centre pixel by board index (when found)
  // Per lookup method (kLookups order): camera-frame centre by board index, empty when invalid.
  std::array<std::vector<std::optional<Eigen::Vector3d>>, kLookups.size()> points;
  // Per lookup method: the lookup's covariance of that centre (mm², camera frame), when it has one.
  std::array<std::vector<std::optional<Eigen::Matrix3d>>, kLookups.size()> covariances;
  std::vector<Eigen::Vector3d> truth;      // true centre in the camera frame, by board index
  double distance_mm = 0.0;                // camera to board grid centre
  double detect_seconds = 0.0;             // detect_board
  double find_circles_grid_seconds = 0.0;  // cv::findCirclesGrid on the same image
  bool find_circles_grid_found = false;
};

// One touch of the corner circles, through the simulated robot.
struct TouchMeasurement {
  int index = 0;                // board circle
  Eigen::Vector3d recorded_mm;  // what the controller reported (base frame)
  Eigen::Vector3d truth_mm;     // the circle centre
};

struct PoseSet {
  std::string name;                        // "close" (the taught poses) or "far"
  std::vector<std::vector<double>> poses;  // robot format
};

// The taught poses, and the same views moved `extra_mm` back along the optical axis.
PoseSet close_poses(const drivers::SimulationConfig& config);
PoseSet far_poses(const drivers::SimulationConfig& config, double extra_mm);

struct CaptureOptions {
  bool time_find_circles_grid = false;  // run the OpenCV detector too, for the speed table
  // plane+range with this calibration instead of one fitted on the captures themselves (the
  // check that fitting on the same noisy frames does not flatter the lookup).
  const RangeCalibration* range_calibration = nullptr;
};

// The range calibration of one pose set: fitted on its found captures, with its samples (to fit
// a wider one over several sets) or why it failed.
struct RangeCalibrationMeasurement {
  std::optional<RangeCalibrationFit> fit;
  std::vector<RangeSample> samples;
  std::string error;
  double seconds = 0.0;  // sampling and fit
};

// Range calibration options for the simulated camera: its amplitude falloff (the integrator
// knows it from the datasheet or a flat-field capture).
RangeCalibrationOptions range_options(const drivers::SimulationConfig& config);

// Renders and measures `poses` with the camera noise seeded by `seed`. The plane+range lookup
// uses the range calibration fitted on these captures (written to `range` when not null); if
// the fit fails its points stay empty.
std::vector<CaptureMeasurement> measure_captures(const drivers::SimulationConfig& config,
                                                 const PoseSet& poses, std::uint64_t seed,
                                                 const CaptureOptions& options = {},
                                                 RangeCalibrationMeasurement* range = nullptr);

// Touches `indices` in order with the robot's touch error seeded by `seed`; `gross_mm` adds a
// fixed error to some circles (by board index), as TouchError::gross_mm does.
std::vector<TouchMeasurement> measure_touches(const drivers::SimulationConfig& config,
                                              const std::vector<int>& indices, std::uint64_t seed,
                                              const std::map<int, Eigen::Vector3d>& gross_mm = {});

// The frame at the picking pose (for the peach table), noise seeded by `seed`.
Frame render_picking_frame(const drivers::SimulationConfig& config, std::uint64_t seed);

}  // namespace handeye::experiment
