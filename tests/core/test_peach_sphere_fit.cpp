// Sphere fitting on one-sided views (spherical caps) against the generating sphere, and the
// geometric fit against the closed-form algebraic one.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "handeye/core/sphere_fit.hpp"

using namespace handeye;

namespace {

// Points of the cap of sphere (c, r) facing the origin (the camera), within `half_angle` of the
// direction toward it, with Gaussian noise along the line of sight.
std::vector<Eigen::Vector3f> cap(const Eigen::Vector3d& c, double r, double half_angle, int n,
                                 double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Vector3d toward = -c.normalized();
  const Eigen::Vector3d e1 = toward.unitOrthogonal(), e2 = toward.cross(e1);
  std::vector<Eigen::Vector3f> points;
  while (static_cast<int>(points.size()) < n) {
    const double cos_t = 1.0 - uni(rng) * (1.0 - std::cos(half_angle));  // uniform on the cap
    const double sin_t = std::sqrt(1.0 - cos_t * cos_t), phi = 2.0 * M_PI * uni(rng);
    const Eigen::Vector3d p =
        c + r * (cos_t * toward + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2));
    points.push_back((p + sigma * noise(rng) * p.normalized()).cast<float>());
  }
  return points;
}

}  // namespace

TEST_CASE("sphere fit recovers an exact cap and agrees with the algebraic fit") {
  const Eigen::Vector3d c(-50, 160, 875);
  const auto points = cap(c, 33.0, 1.2, 800, 0.0, 1);
  const SphereFit fit = fit_sphere(points, {});
  REQUIRE(fit.success);
  CHECK((fit.center - c).norm() < 1e-3);
  CHECK(fit.radius == Approx(33.0).margin(1e-3));
  CHECK(fit.inliers == 800);
  CHECK_FALSE(fit.radius_at_bound);
  const SphereFit closed = fit_sphere_algebraic(points);
  REQUIRE(closed.success);
  CHECK((closed.center - fit.center).norm() < 1e-2);
  CHECK(closed.radius == Approx(fit.radius).margin(1e-2));
}

TEST_CASE("sphere fit ignores gross outliers that ruin a plain least-squares fit") {
  const Eigen::Vector3d c(30, -20, 700);
  auto points = cap(c, 38.0, 1.2, 1500, 1.0, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> box(-60.0, 60.0);
  for (int i = 0; i < 300; ++i)  // 17 % of the points: flying pixels and a leaf edge
    points.push_back((c + Eigen::Vector3d(box(rng), box(rng), box(rng) - 80.0)).cast<float>());
  const SphereFit fit = fit_sphere(points, {});
  REQUIRE(fit.success);
  CHECK((fit.center - c).norm() < 1.0);
  CHECK(fit.radius == Approx(38.0).margin(1.0));
  // Noise along the line of sight shows on the surface normal scaled by cos(incidence): on a cap
  // uniform in cos t over [cos 1.2, 1], rms = sigma · sqrt(E[cos² t]) = 0.705 sigma.
  const double c0 = std::cos(1.2);
  const double expected_rms = std::sqrt((1.0 - c0 * c0 * c0) / (3.0 * (1.0 - c0)));
  CHECK(fit.rms_mm == Approx(expected_rms).margin(0.05));
  const SphereFit naive = fit_sphere_algebraic(points);
  CHECK((naive.center - c).norm() > 5.0);  // why RANSAC is there
}

TEST_CASE("sphere fit pins the radius at a bound when the free fit leaves the range") {
  const Eigen::Vector3d c(0, 0, 600);
  const auto points = cap(c, 20.0, 1.3, 600, 0.2, 4);  // a 20 mm sphere, bounds 25-45
  SphereFitOptions o;
  o.inlier_threshold_mm = 8.0;  // RANSAC must accept a 25 mm sphere on 20 mm data
  const SphereFit fit = refine_sphere(points, c + Eigen::Vector3d(0, 0, 5), 25.0, o);
  REQUIRE(fit.success);
  CHECK(fit.radius_at_bound);
  CHECK(fit.radius == Approx(o.radius_min_mm));
}

TEST_CASE("sphere fit says why it fails") {
  std::vector<Eigen::Vector3f> few(10, Eigen::Vector3f(0, 0, 500));
  const SphereFit fit = fit_sphere(few, {});
  CHECK_FALSE(fit.success);
  CHECK_THAT(fit.failure, Catch::Contains("too few points"));
  std::vector<Eigen::Vector3f> plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.emplace_back(i * 3.0f, j * 3.0f, 800.0f);
  const SphereFit flat = fit_sphere_algebraic(plane);
  CHECK_FALSE(flat.success);
  CHECK_THAT(flat.failure, Catch::Contains("degenerate"));
}
