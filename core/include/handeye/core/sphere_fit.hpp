#pragma once
// Sphere from surface points: RANSAC (PCL's sphere model, radius bounded) for the inliers, then
// a geometric least-squares refinement (Gauss-Newton on the point-to-surface distances
// |p - c| - r), repeated on an inlier band scaled to the measured noise. A TOF camera sees one side
// of a peach, a spherical cap; the bounded radius keeps a shallow cap from trading centre depth for
// radius.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace handeye {

struct SphereFitOptions {
  double radius_min_mm = 25.0;  // peaches of 50-90 mm diameter
  double radius_max_mm = 45.0;
  // |distance to the surface| for an inlier: about 2.5 sigma of the TOF range noise at 1 m and
  // grazing incidence; a tighter one clips the noise and biases the radius low.
  double inlier_threshold_mm = 8.0;
  // That fixed band also admits the outliers lying within it (flying pixels, a leaf edge). So
  // after the first refinement the noise is measured on the inliers (sigma = 1.4826 · median
  // |surface distance|) and the final fit keeps the points within this many sigmas (between
  // min_inlier_band_mm and inlier_threshold_mm). 0 keeps the fixed band. Four, not three: the
  // noise is not one Gaussian (range noise shows as sigma·cos(incidence) on the surface normal,
  // so the median underestimates the face-on part, which a 3-sigma band would clip).
  double inlier_noise_sigmas = 4.0;
  double min_inlier_band_mm = 0.25;  // finer than any TOF camera's range resolution
  int ransac_iterations = 300;
  int min_points = 30;
  int refine_iterations = 20;
};

struct SphereFit {
  bool success = false;
  std::string failure;                               // why not, when success is false
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // mm, frame of the points
  double radius = 0.0;                               // mm
  int inliers = 0;
  double rms_mm = 0.0;           // of the inliers' surface distances after refinement
  bool radius_at_bound = false;  // the free fit left the radius bounds; the radius was clamped
};

SphereFit fit_sphere(const std::vector<Eigen::Vector3f>& points, const SphereFitOptions& options);

// The refinement alone, from a start (exposed for tests): minimizes sum (|p - c| - r)² over the
// points, with r clamped to the bounds (then c alone is refined).
SphereFit refine_sphere(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& center,
                        double radius, const SphereFitOptions& options);

// The silhouette of a sphere seen from the optical centre is a cone: axis u (unit, toward the
// centre) and half-angle a with sin a = r / |c|. The image measures it far better than a noisy
// depth cap measures curvature, so a peach whose outline shows is refined on the cone: c = s·u,
// r = s·sin a, one unknown s. A TOF camera errs along the pixel ray, and the ray through a point
// meets that sphere at range k·s with k fixed by the ray and the cone, so s is a weighted linear
// least-squares fit of the measured ranges (weights cos(incidence), points beyond
// inlier_noise_sigmas robust sigmas left out): no bias from noise that is large against the
// radius, as a surface-distance fit has at 1 m and more. The points must be in the camera frame
// (the cone's apex at the origin). Radius bounds apply (a radius outside them fails: the
// silhouette and the depth disagree).
struct SilhouetteCone {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double half_angle = 0.0;  // radians
};

// The cone through the given unit rays (of silhouette edge pixels), by linear least squares on
// r_i · w = 1 with w = u / cos a. Empty for fewer than 5 rays or a degenerate set.
std::optional<SilhouetteCone> fit_silhouette_cone(const std::vector<Eigen::Vector3d>& rays);

SphereFit refine_sphere_on_cone(const std::vector<Eigen::Vector3f>& points,
                                const SilhouetteCone& cone, double start_distance,
                                const SphereFitOptions& options);

// A TOF camera errs along each pixel's ray, and a surface-distance fit of a one-sided cap with
// noise that is large against the radius drifts toward the camera with a small radius. This
// refines (c, r) on the range residuals instead: |p_i| minus the range at which p_i's ray meets
// the sphere, Gauss-Newton, weights cos(incidence), the points within inlier_noise_sigmas
// robust sigmas (rays that miss the current sphere sit out the iteration). Radius bounds as in
// refine_sphere. The points must be in the camera frame. Returns `start` when the refinement
// fails.
SphereFit refine_sphere_along_rays(const std::vector<Eigen::Vector3f>& points,
                                   const SphereFit& start, const SphereFitOptions& options);

// The closed-form algebraic fit |p|² = 2 c·p + (r² - |c|²) by linear least squares: a second,
// independent method (unbounded radius). success = false for fewer than 4 points or a
// degenerate (coplanar) set.
SphereFit fit_sphere_algebraic(const std::vector<Eigen::Vector3f>& points);

}  // namespace handeye
