#pragma once
// The ray-casting renderer behind the simulated TOF camera. A per-pixel ray table is built once
// from the camera model (distortion included); render() casts every pixel's ray into the scene,
// antialiases the printed pattern by supersampling the pixels its edges cross, and applies the
// TofNoise model. Thread-safe: render() is const and keeps no state between calls.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "handeye/core/camera_model.hpp"
#include "handeye/core/frame.hpp"
#include "handeye/drivers/sim_scene.hpp"
#include "handeye/drivers/tof_noise.hpp"

namespace handeye::drivers {

struct TofRendererOptions {
  CameraModel camera;  // the true optics; Frame::camera reports the same model
  TofNoise noise;
  double min_range_mm = 100.0;  // TM460-E2 working range 0.1-2.4 m
  double max_range_mm = 2400.0;
  bool render_color = true;
  // Sub-samples per axis at pixels crossed by a print edge (n x n) and at object silhouettes.
  // 12 at print edges: 6 x 6 coverage steps, which follow the grid, moved circle outlines by a
  // few thousandths of a pixel, differently at each pose, and shrank the corner circles' pattern
  // by up to 50 ppm (docs/bench.md, session 7). That is a simulator artefact a real sensor's area
  // integration does not have. 12 x 12 costs about a quarter more render time (noisy frame
  // 16.7-17.3 ms against 13.5-13.9 ms, idle machine, docs/devices.md).
  int pattern_supersampling = 12;
  int silhouette_supersampling = 3;
  // Amplitude image scale: intensity = 255 · gain · rho · (reference_distance / d)^exponent.
  double amplitude_gain = 1.0;
  double amplitude_reference_distance_mm = 500.0;
  double amplitude_falloff_exponent = 1.0;  // < 2: the camera's auto exposure compensates part
};

class TofRenderer {
 public:
  // Throws DeviceError(invalid_argument) for a bad camera model or options.
  TofRenderer(TofRendererOptions options, SimScene scene);
  ~TofRenderer();
  TofRenderer(TofRenderer&&) noexcept;
  TofRenderer& operator=(TofRenderer&&) noexcept;

  // One frame seen from `camera_to_base`; `frame_number` selects the noise draw (same number,
  // same noise). timestamp_ns is left 0 for the caller to fill.
  Frame render(const Eigen::Isometry3d& camera_to_base, std::uint64_t frame_number = 0) const;

  const TofRendererOptions& options() const;
  const SimScene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Ground truth helpers for tests and benchmarks.
// Board circle centres in the camera frame (mm), index order.
std::vector<Eigen::Vector3d> true_circle_centers_camera(const BoardPlacement& board,
                                                        const Eigen::Isometry3d& camera_to_base);
// Their projections (pixels); nullopt for a centre behind the camera.
std::vector<std::optional<Eigen::Vector2d>> true_circle_centers_pixel(
    const BoardPlacement& board, const CameraModel& camera,
    const Eigen::Isometry3d& camera_to_base);

}  // namespace handeye::drivers
