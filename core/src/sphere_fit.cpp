#include "handeye/core/sphere_fit.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_sphere.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace handeye {
namespace {

// Surface distances |p - c| - r of the points within `threshold`, or of all when threshold <= 0.
std::vector<int> inlier_indices(const std::vector<Eigen::Vector3f>& points,
                                const Eigen::Vector3d& center, double radius, double threshold) {
  std::vector<int> indices;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i].cast<double>() - center).norm() - radius;
    if (threshold <= 0.0 || std::abs(d) <= threshold) indices.push_back(static_cast<int>(i));
  }
  return indices;
}

// Gauss-Newton on f_i = |p_i - c| - r. With `fixed_radius` only c moves.
void gauss_newton(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                  Eigen::Vector3d& center, double& radius, bool fixed_radius, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
    Eigen::Vector4d jtf = Eigen::Vector4d::Zero();
    for (int i : indices) {
      const Eigen::Vector3d d = points[i].cast<double>() - center;
      const double n = d.norm();
      if (n < 1e-9) continue;
      Eigen::Vector4d j;
      j << -d / n, -1.0;
      const double f = n - radius;
      jtj += j * j.transpose();
      jtf += j * f;
    }
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    if (fixed_radius) {
      step.head<3>() = -jtj.topLeftCorner<3, 3>().ldlt().solve(jtf.head<3>());
    } else {
      step = -jtj.ldlt().solve(jtf);
    }
    if (!step.allFinite()) return;
    center += step.head<3>();
    radius += step[3];
    if (step.norm() < 1e-7) return;
  }
}

double rms_of(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
              const Eigen::Vector3d& center, double radius) {
  double sum = 0.0;
  for (int i : indices) {
    const double d = (points[i].cast<double>() - center).norm() - radius;
    sum += d * d;
  }
  return indices.empty() ? 0.0 : std::sqrt(sum / indices.size());
}

}  // namespace

SphereFit refine_sphere(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& center,
                        double radius, const SphereFitOptions& options) {
  SphereFit fit;
  fit.center = center;
  fit.radius = radius;
  // Two rounds: refine on the inliers of the start, then on the inliers of the refined sphere.
  std::vector<int> indices = inlier_indices(points, center, radius, options.inlier_threshold_mm);
  for (int round = 0; round < 2; ++round) {
    if (static_cast<int>(indices.size()) < std::max(4, options.min_points)) {
      fit.failure = "too few points near the sphere (" + std::to_string(indices.size()) +
                    ", need " + std::to_string(std::max(4, options.min_points)) + ")";
      return fit;
    }
    Eigen::Vector3d c = fit.center;
    double r = fit.radius;
    gauss_newton(points, indices, c, r, false, options.refine_iterations);
    fit.radius_at_bound = !(r >= options.radius_min_mm && r <= options.radius_max_mm);
    if (fit.radius_at_bound) {
      // The free fit left the bounds: the radius is pinned at the nearer bound, the centre
      // refined alone from the start.
      c = fit.center;
      r = std::clamp(r, options.radius_min_mm, options.radius_max_mm);
      if (!std::isfinite(r))
        r = std::clamp(fit.radius, options.radius_min_mm, options.radius_max_mm);
      gauss_newton(points, indices, c, r, true, options.refine_iterations);
    }
    fit.center = c;
    fit.radius = r;
    indices = inlier_indices(points, c, r, options.inlier_threshold_mm);
  }
  fit.inliers = static_cast<int>(indices.size());
  fit.rms_mm = rms_of(points, indices, fit.center, fit.radius);
  fit.success = fit.center.allFinite() && std::isfinite(fit.radius) &&
                fit.inliers >= std::max(4, options.min_points);
  if (!fit.success && fit.failure.empty()) fit.failure = "the refinement did not converge";
  return fit;
}

SphereFit fit_sphere(const std::vector<Eigen::Vector3f>& points, const SphereFitOptions& options) {
  SphereFit fit;
  if (static_cast<int>(points.size()) < std::max(4, options.min_points)) {
    fit.failure = "too few points (" + std::to_string(points.size()) + ", need " +
                  std::to_string(std::max(4, options.min_points)) + ")";
    return fit;
  }
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  // PCL's sampler is seeded with a constant unless asked otherwise: results are repeatable.
  auto model = pcl::make_shared<pcl::SampleConsensusModelSphere<pcl::PointXYZ>>(cloud);
  model->setRadiusLimits(options.radius_min_mm, options.radius_max_mm);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options.inlier_threshold_mm);
  ransac.setMaxIterations(options.ransac_iterations);
  Eigen::VectorXf coefficients;
  if (!ransac.computeModel() ||
      (ransac.getModelCoefficients(coefficients), coefficients.size() != 4)) {
    fit.failure = "RANSAC found no sphere with a radius in [" +
                  std::to_string(options.radius_min_mm) + ", " +
                  std::to_string(options.radius_max_mm) + "] mm";
    return fit;
  }
  const SphereFit coarse =
      refine_sphere(points, coefficients.head<3>().cast<double>(), coefficients[3], options);
  if (!coarse.success || options.inlier_noise_sigmas <= 0.0) return coarse;
  // The noise from the coarse inliers (robust: the outliers inside the fixed band do not
  // inflate a median), then the final band at inlier_noise_sigmas of it.
  std::vector<double> distances;
  distances.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    const double d = std::abs((p.cast<double>() - coarse.center).norm() - coarse.radius);
    if (d <= options.inlier_threshold_mm) distances.push_back(d);
  }
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  const double sigma = 1.4826 * distances[distances.size() / 2];
  SphereFitOptions narrow = options;
  narrow.inlier_threshold_mm = std::clamp(options.inlier_noise_sigmas * sigma,
                                          options.min_inlier_band_mm, options.inlier_threshold_mm);
  const SphereFit fine = refine_sphere(points, coarse.center, coarse.radius, narrow);
  return fine.success ? fine : coarse;
}

std::optional<SilhouetteCone> fit_silhouette_cone(const std::vector<Eigen::Vector3d>& rays) {
  if (rays.size() < 5) return std::nullopt;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& r : rays) {
    const Eigen::Vector3d n = r.normalized();
    ata += n * n.transpose();
    atb += n;
  }
  const Eigen::Vector3d w = ata.ldlt().solve(atb);
  if (!w.allFinite() || w.norm() <= 1.0) return std::nullopt;
  SilhouetteCone cone;
  cone.axis = w.normalized();
  cone.half_angle = std::acos(1.0 / w.norm());
  return cone;
}

SphereFit refine_sphere_on_cone(const std::vector<Eigen::Vector3f>& points,
                                const SilhouetteCone& cone, double start_distance,
                                const SphereFitOptions& options) {
  SphereFit fit;
  const double sin_a = std::sin(cone.half_angle), cos2_a = 1.0 - sin_a * sin_a;
  const Eigen::Vector3d& u = cone.axis;
  // Per point: measured range m, the front intersection k·s of its ray with the sphere, and the
  // weight cos(incidence) (the range variance grows as the return falls with the incidence).
  struct Ray {
    int index;
    double m, k, w;
  };
  std::vector<Ray> rays;
  rays.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    const double m = p.norm();
    if (!(m > 0.0)) continue;
    const double c = p.dot(u) / m;
    const double disc = c * c - cos2_a;
    if (c <= 0.0 || disc <= 0.0) continue;  // the ray misses the cone: a rim or flying pixel
    const double root = std::sqrt(disc);
    rays.push_back({static_cast<int>(i), m, c - root, std::max(root / sin_a, 0.05)});
  }
  const int need = std::max(4, options.min_points);
  if (static_cast<int>(rays.size()) < need) {
    fit.failure = "too few points inside the silhouette's cone";
    return fit;
  }
  // Robust start: the median of the per-ray distances m / k (start_distance breaks no tie).
  std::vector<double> ratios(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) ratios[i] = rays[i].m / rays[i].k;
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  double s = std::isfinite(ratios[ratios.size() / 2]) ? ratios[ratios.size() / 2] : start_distance;
  // Weighted least squares on the range residuals m - k·s (linear in s), on the points within
  // inlier_noise_sigmas robust sigmas, re-selected a few times.
  std::vector<double> residuals(rays.size());
  std::vector<int> indices;
  for (int round = 0; round < 5; ++round) {
    for (std::size_t i = 0; i < rays.size(); ++i)
      residuals[i] = std::abs(rays[i].m - rays[i].k * s);
    std::vector<double> sorted = residuals;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double sigmas = options.inlier_noise_sigmas > 0.0 ? options.inlier_noise_sigmas : 4.0;
    const double band =
        std::max(sigmas * 1.4826 * sorted[sorted.size() / 2], options.min_inlier_band_mm);
    double kk = 0.0, km = 0.0;
    indices.clear();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (residuals[i] > band) continue;
      kk += rays[i].w * rays[i].k * rays[i].k;
      km += rays[i].w * rays[i].k * rays[i].m;
      indices.push_back(rays[i].index);
    }
    if (static_cast<int>(indices.size()) < need || !(kk > 0.0)) break;
    const double next = km / kk;
    const bool converged = std::abs(next - s) < 1e-6;
    s = next;
    if (converged) break;
  }
  fit.center = s * u;
  fit.radius = s * sin_a;
  fit.inliers = static_cast<int>(indices.size());
  fit.rms_mm = rms_of(points, indices, fit.center, fit.radius);
  if (!(fit.radius >= options.radius_min_mm && fit.radius <= options.radius_max_mm)) {
    fit.failure = "the silhouette's sphere has radius " + std::to_string(fit.radius) +
                  " mm, outside the bounds";
    return fit;
  }
  fit.success = fit.center.allFinite() && fit.inliers >= need;
  if (!fit.success) fit.failure = "too few points near the silhouette's sphere";
  return fit;
}

SphereFit refine_sphere_along_rays(const std::vector<Eigen::Vector3f>& points,
                                   const SphereFit& start, const SphereFitOptions& options) {
  if (!start.success) return start;
  Eigen::Vector3d c = start.center;
  double r = start.radius;
  bool pinned = start.radius_at_bound;
  const int need = std::max(4, options.min_points);
  const double sigmas = options.inlier_noise_sigmas > 0.0 ? options.inlier_noise_sigmas : 4.0;
  std::vector<int> indices;
  std::vector<double> residuals;
  for (int it = 0; it < options.refine_iterations; ++it) {
    // Range residuals of the rays that meet the sphere, and the robust band on them.
    struct Row {
      int index;
      double e, w;
      Eigen::Vector4d j;
    };
    std::vector<Row> rows;
    rows.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d p = points[i].cast<double>();
      const double m = p.norm();
      if (!(m > 0.0)) continue;
      const Eigen::Vector3d d = p / m;
      const double b = d.dot(c), disc = b * b - c.squaredNorm() + r * r;
      if (disc <= 1e-9 * r * r) continue;
      const double q = std::sqrt(disc);
      Row row;
      row.index = static_cast<int>(i);
      row.e = m - (b - q);
      row.w = std::max(q / r, 0.05);           // cos(incidence)
      row.j << -(d - (b * d - c) / q), r / q;  // d e / d (c, r)
      rows.push_back(row);
    }
    if (static_cast<int>(rows.size()) < need) return start;
    residuals.resize(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) residuals[k] = std::abs(rows[k].e);
    std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
    const double band =
        std::max(sigmas * 1.4826 * residuals[residuals.size() / 2], options.min_inlier_band_mm);
    Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
    Eigen::Vector4d jte = Eigen::Vector4d::Zero();
    indices.clear();
    for (const Row& row : rows) {
      if (std::abs(row.e) > band) continue;
      // Rim rays have huge Jacobians (q -> 0): the weight cos(incidence) squared keeps them from
      // steering the step; their range noise is the largest too.
      const double w = row.w * row.w;
      jtj += w * row.j * row.j.transpose();
      jte += w * row.j * row.e;
      indices.push_back(row.index);
    }
    if (static_cast<int>(indices.size()) < need) return start;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    if (pinned) {
      step.head<3>() = -jtj.topLeftCorner<3, 3>().ldlt().solve(jte.head<3>());
    } else {
      step = -jtj.ldlt().solve(jte);
    }
    if (!step.allFinite()) return start;
    c += step.head<3>();
    r += step[3];
    if (r < options.radius_min_mm || r > options.radius_max_mm) {
      r = std::clamp(r, options.radius_min_mm, options.radius_max_mm);
      pinned = true;
    }
    if (step.norm() < 1e-3) break;  // a micrometre: far below the range noise
  }
  SphereFit fit;
  fit.center = c;
  fit.radius = r;
  fit.radius_at_bound = pinned;
  fit.inliers = static_cast<int>(indices.size());
  fit.rms_mm = rms_of(points, indices, c, r);
  fit.success = c.allFinite() && std::isfinite(r) && fit.inliers >= need;
  return fit.success ? fit : start;
}

SphereFit fit_sphere_algebraic(const std::vector<Eigen::Vector3f>& points) {
  SphereFit fit;
  if (points.size() < 4) {
    fit.failure = "too few points (" + std::to_string(points.size()) + ", need 4)";
    return fit;
  }
  // |p|² = 2 c·p + k with k = r² - |c|²: linear in (c, k). Centred on the mean for conditioning.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::MatrixXd a(points.size(), 4);
  Eigen::VectorXd b(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = points[i].cast<double>() - mean;
    a.row(i) << 2.0 * q.transpose(), 1.0;
    b[i] = q.squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  if (s[3] < 1e-9 * s[0]) {
    fit.failure = "degenerate point set (coplanar or collinear)";
    return fit;
  }
  const Eigen::Vector4d x = svd.solve(b);
  const Eigen::Vector3d c = x.head<3>();
  const double r2 = x[3] + c.squaredNorm();
  if (!(r2 > 0.0)) {
    fit.failure = "degenerate point set (no real sphere)";
    return fit;
  }
  fit.center = c + mean;
  fit.radius = std::sqrt(r2);
  std::vector<int> all(points.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  fit.inliers = static_cast<int>(points.size());
  fit.rms_mm = rms_of(points, all, fit.center, fit.radius);
  fit.success = true;
  return fit;
}

}  // namespace handeye
