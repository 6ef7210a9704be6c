#include "experiment_captures.hpp"

#include <chrono>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "handeye/core/depth_cloud.hpp"
#include "handeye/drivers/simulated_camera.hpp"
#include "handeye/drivers/simulated_robot.hpp"

namespace handeye::experiment {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Eigen::Vector3d grid_centre_base(const drivers::BoardPlacement& board) {
  return board.board_to_base * Eigen::Vector3d((board.spec.cols - 1) * board.spec.spacing_mm / 2,
                                               (board.spec.rows - 1) * board.spec.spacing_mm / 2,
                                               0.0);
}

}  // namespace

PoseSet close_poses(const drivers::SimulationConfig& config) {
  return {"close", config.taught_poses};
}

PoseSet far_poses(const drivers::SimulationConfig& config, double extra_mm) {
  PoseSet set{"far", {}};
  const PoseFormat& format = config.robot.format;
  const Eigen::Isometry3d& camera_to_end = config.camera.camera_to_end;
  for (const auto& pose : config.taught_poses) {
    Eigen::Isometry3d camera_to_base = pose_to_transform(pose, format) * camera_to_end;
    // Back along the optical axis: the same view of the board, from farther (higher) up.
    camera_to_base.translation() -= extra_mm * camera_to_base.linear().col(2);
    set.poses.push_back(transform_to_pose(camera_to_base * camera_to_end.inverse(), format));
  }
  return set;
}

RangeCalibrationOptions range_options(const drivers::SimulationConfig& config) {
  RangeCalibrationOptions o;
  o.amplitude_falloff_exponent = config.camera.renderer.amplitude_falloff_exponent;
  o.amplitude_reference_mm = config.camera.renderer.amplitude_reference_distance_mm;
  return o;
}

std::vector<CaptureMeasurement> measure_captures(const drivers::SimulationConfig& config,
                                                 const PoseSet& poses, std::uint64_t seed,
                                                 const CaptureOptions& options,
                                                 RangeCalibrationMeasurement* range) {
  drivers::SimulatedCameraConfig camera_config = config.camera;
  camera_config.renderer.noise.seed = seed;
  camera_config.renderer.render_color = false;  // the calibration uses intensity and depth only
  Eigen::Isometry3d end_to_base = Eigen::Isometry3d::Identity();
  drivers::SimulatedCamera camera(camera_config, config.scene,
                                  [&end_to_base] { return end_to_base; });
  camera.open();

  const drivers::BoardPlacement& board = *config.scene.board;
  const BoardSpec& spec = board.spec;
  std::vector<CaptureMeasurement> out;
  std::vector<Frame> frames;
  std::vector<BoardDetection> detections;
  for (const auto& pose : poses.poses) {
    CaptureMeasurement m;
    m.pose = pose;
    m.end_to_base = pose_to_transform(pose, config.robot.format);
    end_to_base = m.end_to_base;
    const Eigen::Isometry3d base_to_camera =
        (m.end_to_base * config.camera.camera_to_end).inverse();
    for (int k = 0; k < spec.circle_count(); ++k)
      m.truth.push_back(base_to_camera * board.circle_center_base(k));
    m.distance_mm = (base_to_camera * grid_centre_base(board)).norm();
    for (auto& p : m.points) p.assign(spec.circle_count(), std::nullopt);
    for (auto& p : m.covariances) p.assign(spec.circle_count(), std::nullopt);
    m.pixels.assign(spec.circle_count(), Eigen::Vector2d::Zero());

    frames.push_back(camera.capture());
    const Frame& frame = frames.back();
    const auto start = std::chrono::steady_clock::now();
    detections.push_back(detect_board(frame.intensity, spec, {}, &frame.camera));
    const BoardDetection& detection = detections.back();
    m.detect_seconds = seconds_since(start);
    if (options.time_find_circles_grid) {
      std::vector<cv::Point2f> centres;
      const auto cv_start = std::chrono::steady_clock::now();
      m.find_circles_grid_found = cv::findCirclesGrid(
          frame.intensity, cv::Size(spec.cols, spec.rows), centres, cv::CALIB_CB_SYMMETRIC_GRID);
      m.find_circles_grid_seconds = seconds_since(cv_start);
    }
    m.found = detection.found;
    m.error = detection.error;
    if (detection.found)
      for (const DetectedCircle& c : detection.circles) m.pixels[c.index] = c.center_px;
    out.push_back(std::move(m));
  }

  // The range calibration from these very captures (board poses from their circles), as an
  // integrator with only the calibration captures would fit it.
  RangeCalibrationMeasurement local;
  RangeCalibrationMeasurement& rc = range ? *range : local;
  if (!options.range_calibration) {
    const auto start = std::chrono::steady_clock::now();
    const RangeCalibrationOptions ro = range_options(config);
    try {
      for (std::size_t j = 0; j < frames.size(); ++j) {
        if (!detections[j].found) continue;
        const Eigen::Isometry3d pose =
            board_pose_from_detection(detections[j], spec, frames[j].camera);
        const std::vector<RangeSample> s =
            collect_range_samples(frames[j], pose, spec, ro, static_cast<int>(j));
        rc.samples.insert(rc.samples.end(), s.begin(), s.end());
      }
      rc.fit = fit_range_model(rc.samples, ro);
    } catch (const std::invalid_argument& e) {
      rc.error = e.what();
    }
    rc.seconds = seconds_since(start);
  }

  const RangeCalibration* correction = options.range_calibration
                                           ? options.range_calibration
                                           : (rc.fit ? &rc.fit->calibration : nullptr);
  const cv::Mat rays = correction && !frames.empty() ? ray_table(frames[0].camera) : cv::Mat();
  for (std::size_t j = 0; j < frames.size(); ++j) {
    if (!detections[j].found) continue;
    CaptureMeasurement& m = out[j];
    Frame corrected;
    for (std::size_t l = 0; l < kLookups.size(); ++l) {
      const Frame* frame = &frames[j];
      if (kLookups[l].range_corrected) {
        if (!correction) continue;
        corrected = frames[j];
        corrected.depth = frames[j].depth.clone();
        correction->apply(corrected, rays);
        frame = &corrected;
      }
      const std::vector<PointLookup> looked =
          lookup_points(frame->cloud, frame->camera, detections[j], kLookups[l].method);
      for (std::size_t i = 0; i < looked.size() && i < detections[j].circles.size(); ++i) {
        m.points[l][detections[j].circles[i].index] = looked[i].point;
        m.covariances[l][detections[j].circles[i].index] = looked[i].covariance;
      }
    }
  }
  return out;
}

std::vector<TouchMeasurement> measure_touches(const drivers::SimulationConfig& config,
                                              const std::vector<int>& indices, std::uint64_t seed,
                                              const std::map<int, Eigen::Vector3d>& gross_mm) {
  drivers::SimulatedRobotConfig robot_config = config.robot;
  robot_config.linear_speed_mm_s = 0.0;  // instant moves: the bench measures, it does not wait
  robot_config.angular_speed_deg_s = 0.0;
  robot_config.touch.seed = seed;
  robot_config.touch.gross_mm = gross_mm;
  drivers::SimulatedRobot robot(robot_config);
  robot.connect();
  std::vector<TouchMeasurement> out;
  for (int index : indices) {
    const drivers::TouchRecord r = robot.move_tcp_to_circle(*config.scene.board, index);
    out.push_back({index, r.recorded_base_mm, r.true_center_base_mm});
  }
  return out;
}

Frame render_picking_frame(const drivers::SimulationConfig& config, std::uint64_t seed) {
  drivers::SimulatedCameraConfig camera_config = config.camera;
  camera_config.renderer.noise.seed = seed;
  const Eigen::Isometry3d end_to_base = pose_to_transform(config.picking_pose, config.robot.format);
  drivers::SimulatedCamera camera(camera_config, config.scene,
                                  [end_to_base] { return end_to_base; });
  camera.open();
  return camera.capture();
}

}  // namespace handeye::experiment
