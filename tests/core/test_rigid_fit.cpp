// The weighted rigid fits (SVD, formulas 6-16, and dual quaternion, Walker et al. 1991) against
// exact data built from known transforms, the reflection case, weights, and each other.
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <random>

#include "handeye/core/dual_quaternion_fit.hpp"
#include "handeye/core/pose.hpp"
#include "handeye/core/rigid_fit.hpp"

using namespace handeye;

namespace {

Eigen::Isometry3d random_transform(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  x.translation() = 200.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  return x;
}

std::vector<Eigen::Vector3d> random_points(std::mt19937_64& rng, int n, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), 600.0 + u(rng));
  return p;
}

double max_difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.linear() - b.linear()).cwiseAbs().maxCoeff(),
                  (a.translation() - b.translation()).cwiseAbs().maxCoeff());
}

}  // namespace

TEST_CASE("rigid fits recover an exact transform to 1e-9") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d truth = random_transform(rng);
    const int n = 3 + trial % 40;
    const auto camera = random_points(rng, n, 150.0);
    std::vector<Eigen::Vector3d> end;
    for (const auto& p : camera) end.push_back(truth * p);
    const RigidFit svd = fit_rigid_svd(camera, end);
    const RigidFit dq = fit_rigid_dual_quaternion(camera, end);
    REQUIRE(svd.ok);
    REQUIRE(dq.ok);
    // Translations are hundreds of mm: 1e-9 relative to the data, as absolute differences.
    CHECK(max_difference(svd.camera_to_end, truth) < 1e-9);
    CHECK(max_difference(dq.camera_to_end, truth) < 1e-8);
  }
}

TEST_CASE("a planar mirrored point set still gives a proper rotation") {
  // Coplanar points: the plane's normal is free for the SVD, and formula (15) alone may return a
  // reflection (det = −1). The guard must pick the proper rotation that fits exactly.
  std::vector<Eigen::Vector3d> camera = {
      {0, 0, 0}, {100, 0, 0}, {0, 80, 0}, {100, 80, 0}, {50, 40, 0}};
  const Eigen::Isometry3d truth = [] {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    x.translation() = Eigen::Vector3d(10, -20, 30);
    return x;
  }();
  std::vector<Eigen::Vector3d> end;
  for (const auto& p : camera) end.push_back(truth * p);
  const RigidFit fit = fit_rigid_svd(camera, end);
  REQUIRE(fit.ok);
  CHECK(fit.camera_to_end.linear().determinant() == Approx(1.0).margin(1e-12));
  CHECK(max_difference(fit.camera_to_end, truth) < 1e-9);

  // Data that truly is a mirror image: the best proper rotation, never a reflection.
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : camera) mirrored.emplace_back(-p.x(), p.y(), p.z() + 0.01 * p.x());
  const RigidFit m = fit_rigid_svd(camera, mirrored);
  REQUIRE(m.ok);
  CHECK(m.camera_to_end.linear().determinant() == Approx(1.0).margin(1e-12));
  CHECK((m.camera_to_end.linear().transpose() * m.camera_to_end.linear() -
         Eigen::Matrix3d::Identity())
            .norm() < 1e-12);
}

TEST_CASE("a zero weight removes a point from the fit") {
  std::mt19937_64 rng(5);
  const Eigen::Isometry3d truth = random_transform(rng);
  const auto camera = random_points(rng, 12, 100.0);
  std::vector<Eigen::Vector3d> end;
  for (const auto& p : camera) end.push_back(truth * p);
  end[4] += Eigen::Vector3d(30, -20, 50);  // a gross error
  std::vector<double> w(camera.size(), 1.0);
  w[4] = 0.0;
  CHECK(max_difference(fit_rigid_svd(camera, end, w).camera_to_end, truth) < 1e-9);
  CHECK(max_difference(fit_rigid_dual_quaternion(camera, end, w).camera_to_end, truth) < 1e-8);
  CHECK(max_difference(fit_rigid_svd(camera, end).camera_to_end, truth) > 1.0);
  CHECK_FALSE(fit_rigid_svd(camera, end, std::vector<double>(camera.size(), 0.0)).ok);
}

TEST_CASE("dual-quaternion and SVD fits agree on noisy weighted data") {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d truth = random_transform(rng);
    const auto camera = random_points(rng, 40, 120.0);
    std::vector<Eigen::Vector3d> end;
    std::vector<double> w;
    for (const auto& p : camera) {
      end.push_back(truth * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      w.push_back(weight(rng));
    }
    const RigidFit svd = fit_rigid_svd(camera, end, w);
    const RigidFit dq = fit_rigid_dual_quaternion(camera, end, w);
    // Both minimise the same weighted sum of squares: one minimum, two closed forms.
    CHECK(rotation_angle_between(svd.camera_to_end.linear(), dq.camera_to_end.linear()) < 1e-9);
    CHECK((svd.camera_to_end.translation() - dq.camera_to_end.translation()).norm() < 1e-7);
  }
}

namespace {

// The guarded Kabsch rotation straight from the definition: weighted centroids, H, a full
// Jacobi SVD and R = V diag(1, 1, det(V Uᵀ)) Uᵀ, nothing shared with rigid_fit.cpp.
Eigen::Isometry3d reference_fit(const std::vector<Eigen::Vector3d>& camera,
                                const std::vector<Eigen::Vector3d>& end,
                                const std::vector<double>& w) {
  double sw = 0.0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero(), me = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < camera.size(); ++i) {
    sw += w[i];
    mc += w[i] * camera[i];
    me += w[i] * end[i];
  }
  mc /= sw;
  me /= sw;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < camera.size(); ++i)
    h += w[i] * (camera[i] - mc) * (end[i] - me).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d d =
      Eigen::Vector3d(1.0, 1.0,
                      (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0)
          .asDiagonal();
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = svd.matrixV() * d * svd.matrixU().transpose();
  x.translation() = me - x.linear() * mc;
  return x;
}

}  // namespace

TEST_CASE("sums with moved weights and a warm-started rotation give the reference fit") {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int warm_cases = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d truth = random_transform(rng);
    const int n = 4 + trial % 40;
    const auto camera = random_points(rng, n, 150.0);
    std::vector<Eigen::Vector3d> end;
    for (const auto& c : camera) end.push_back(truth * c + Eigen::Vector3d(g(rng), g(rng), g(rng)));
    // Some points down-weighted, one excluded: the sums of all-ones plus (w - 1)·point.
    std::vector<double> w(static_cast<std::size_t>(n), 1.0);
    RigidFitSums sums = rigid_fit_sums(camera, end, {});
    for (int i = 0; i < n; i += 3) {
      const auto k = static_cast<std::size_t>(i);
      w[k] = i == 0 ? 0.0 : u01(rng);
      sums.add(w[k] - 1.0, camera[k], end[k]);
    }
    const Eigen::Isometry3d reference = reference_fit(camera, end, w);
    CHECK(max_difference(fit_rigid_svd(camera, end, w).camera_to_end, reference) < 1e-10);
    CHECK(max_difference(fit_rigid_svd(sums).camera_to_end, reference) < 1e-10);
    // Warm starts from near (an IRLS step) to far (90 degrees off): the same rotation.
    for (double angle : {1e-7, 1e-3, 0.1, 1.5}) {
      const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const Eigen::Matrix3d warm = reference.linear() * Eigen::AngleAxisd(angle, axis).matrix();
      const RigidFit fit = fit_rigid_svd(sums, &warm);
      REQUIRE(fit.ok);
      CHECK(max_difference(fit.camera_to_end, reference) < 1e-10);
      CHECK(fit.camera_to_end.linear().determinant() == Approx(1.0).margin(1e-12));
      ++warm_cases;
    }
  }
  CHECK(warm_cases == 800);
}

TEST_CASE("coplanar camera points (rank-2 H): any warm start gets the guarded rotation") {
  // det(H) = 0, where the cold path goes to the SVD; the warm refinement must land on the same
  // rotation or hand over to it.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<Eigen::Vector3d> camera, end;
  for (int i = 0; i < 12; ++i) {
    camera.emplace_back(u(rng), u(rng), 0.0);
    end.emplace_back(camera.back().x(), camera.back().y(), 0.3 * u(rng));
  }
  const std::vector<double> w(camera.size(), 1.0);
  const Eigen::Isometry3d reference = reference_fit(camera, end, w);
  const RigidFitSums sums = rigid_fit_sums(camera, end, {});
  const Eigen::Matrix3d warms[] = {Eigen::Matrix3d::Identity(),
                                   Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitX()).matrix(),
                                   reference.linear()};
  for (const Eigen::Matrix3d& warm : warms) {
    const RigidFit fit = fit_rigid_svd(sums, &warm);
    REQUIRE(fit.ok);
    CHECK(max_difference(fit.camera_to_end, reference) < 1e-9);
  }
}
