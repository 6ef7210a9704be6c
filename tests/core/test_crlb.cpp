// The Cramér-Rao bound of camera_to_end (hand_eye_crlb.hpp) against closed forms on trivial
// geometries, and against Monte-Carlo of the maximum-likelihood estimator (hand_eye_ml.hpp) on a
// seeded synthetic rig: the ML estimate's RMS error must approach the bound, and a plain SVD fit
// must not beat it.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "handeye/core/hand_eye_crlb.hpp"
#include "handeye/core/hand_eye_ml.hpp"
#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

using namespace handeye;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Six points ±a on the axes: centred, so rotation and translation decouple, and
// Σ(|p|²I − ppᵀ) = 4a²I.
std::vector<Eigen::Vector3d> axis_points(double a) {
  return {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
}

HandEyeCrlbInput one_capture(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& cov,
                             double touch_sigma) {
  HandEyeCrlbInput in;
  in.end_to_base = {Eigen::Isometry3d::Identity()};
  in.touch_base = points;
  in.touch_sigma_mm = touch_sigma;
  for (int k = 0; k < static_cast<int>(points.size()); ++k) in.observations.push_back({0, k, cov});
  return in;
}

Eigen::Isometry3d make_pose(const Eigen::Vector3d& rotvec, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (rotvec.norm() > 0)
    t.linear() = Eigen::AngleAxisd(rotvec.norm(), rotvec.normalized()).matrix();
  t.translation() = translation;
  return t;
}

// A camera at `distance` from `target`, looking at it from direction `from` (unit, base frame),
// rolled by `roll` about its optical axis: camera_to_base.
Eigen::Isometry3d look_at(const Eigen::Vector3d& target, const Eigen::Vector3d& from,
                          double distance, double roll) {
  const Eigen::Vector3d z = -from.normalized();  // optical axis toward the target
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitX());
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r << x, y, z;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).matrix();
  t.translation() = target - distance * z;
  return t;
}

// The paper's rig in miniature: a 4x5 board, 50 mm spacing, on the table; the four corner
// circles touched; eight captures from 500-900 mm with varied tilts and rolls. Depth noise
// dominates (TOF), as on the real camera.
struct Rig {
  Eigen::Isometry3d camera_to_end = make_pose({0.05, -0.08, 1.6}, {45.0, -62.0, 88.0});
  std::vector<Eigen::Isometry3d> end_to_base;
  std::vector<Eigen::Vector3d> touch_base;
  Eigen::Matrix3d camera_cov = diagonal_covariance({0.6, 0.6, 2.5});
  double touch_sigma = 0.3;
};

Rig make_rig() {
  Rig rig;
  const Eigen::Vector3d origin(450, -100, 0);
  for (const auto& [row, col] : {std::pair{0, 0}, {0, 4}, {3, 0}, {3, 4}})
    rig.touch_base.push_back(origin + Eigen::Vector3d(row * 50.0, col * 50.0, 0));
  const Eigen::Vector3d centre = origin + Eigen::Vector3d(75, 100, 0);
  const double distances[] = {520, 600, 680, 760, 840, 900, 560, 720};
  for (int j = 0; j < 8; ++j) {
    const double azimuth = j * std::numbers::pi / 4;
    const double tilt = (10.0 + 3.0 * j) / kDeg;
    const Eigen::Vector3d from(std::sin(tilt) * std::cos(azimuth),
                               std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
    const Eigen::Isometry3d camera_to_base = look_at(centre, from, distances[j], 0.3 * j - 1.0);
    rig.end_to_base.push_back(camera_to_base * rig.camera_to_end.inverse());
  }
  return rig;
}

HandEyeCrlbInput crlb_input(const Rig& rig) {
  HandEyeCrlbInput in;
  in.camera_to_end = rig.camera_to_end;
  in.end_to_base = rig.end_to_base;
  in.touch_base = rig.touch_base;
  in.touch_sigma_mm = rig.touch_sigma;
  for (int j = 0; j < static_cast<int>(rig.end_to_base.size()); ++j)
    for (int k = 0; k < static_cast<int>(rig.touch_base.size()); ++k)
      in.observations.push_back({j, k, rig.camera_cov});
  return in;
}

}  // namespace

TEST_CASE("CRLB: closed form with exact touch points, one capture, centred points") {
  const double sigma = 0.7, a = 100.0;
  const auto points = axis_points(a);
  const HandEyeCrlb b =
      hand_eye_crlb(one_capture(points, sigma * sigma * Eigen::Matrix3d::Identity(), 0.0));
  REQUIRE(b.valid);
  // Translation: the mean of N points, σ²/N per axis; rotation: σ²/(4a²) per axis.
  const double n = static_cast<double>(points.size());
  for (int i = 0; i < 3; ++i) {
    CHECK(b.covariance(i + 3, i + 3) == Approx(sigma * sigma / n).epsilon(1e-9));
    CHECK(b.covariance(i, i) == Approx(sigma * sigma / (4 * a * a)).epsilon(1e-9));
  }
  CHECK(b.translation_rms_mm == Approx(std::sqrt(3 * sigma * sigma / n)).epsilon(1e-9));
  CHECK(b.rotation_rms_deg == Approx(std::sqrt(3.0) * sigma / (2 * a) * kDeg).epsilon(1e-9));
  CHECK(b.covariance.topRightCorner<3, 3>().cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("CRLB: one capture with noisy touch points adds the variances (Schur complement)") {
  // With one capture each centre is seen once by the camera and once by the needle, so
  // c_k − b̃_k carries noise of variance σ_cam² + σ_touch²: the known-b bound with that sum.
  const double sc = 0.8, st = 0.5, a = 80.0;
  const auto points = axis_points(a);
  const HandEyeCrlb b =
      hand_eye_crlb(one_capture(points, sc * sc * Eigen::Matrix3d::Identity(), st));
  REQUIRE(b.valid);
  const double s2 = sc * sc + st * st, n = static_cast<double>(points.size());
  for (int i = 0; i < 3; ++i) {
    CHECK(b.covariance(i + 3, i + 3) == Approx(s2 / n).epsilon(1e-9));
    CHECK(b.covariance(i, i) == Approx(s2 / (4 * a * a)).epsilon(1e-9));
  }
}

TEST_CASE("CRLB: anisotropic camera noise is rotated into the end frame") {
  // Centred points, known touch points: Cov(δt) = R Σ Rᵀ / N exactly.
  const Eigen::Matrix3d cov = diagonal_covariance({0.5, 0.9, 3.0});
  HandEyeCrlbInput in = one_capture(axis_points(120.0), cov, 0.0);
  in.camera_to_end = make_pose({0.3, -0.7, 1.1}, {10, 20, 30});
  // Put the points where the camera sees them at p_cam = ±a e_i: b = X·p_cam (T = I).
  for (auto& p : in.touch_base) p = in.camera_to_end * p;
  const HandEyeCrlb b = hand_eye_crlb(in);
  REQUIRE(b.valid);
  const Eigen::Matrix3d r = in.camera_to_end.linear();
  const Eigen::Matrix3d expected = r * cov * r.transpose() / 6.0;
  CHECK((b.covariance.bottomRightCorner<3, 3>() - expected).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("CRLB: several captures determine X without the touch points (AX = XB)") {
  // With exact camera points, T_j·X·c_jk = b_k for every capture j: the captures' consistency
  // fixes X whatever the needle's error, so the bound tends to zero with the camera noise even
  // with noisy touches. One capture has no such consistency: the touch noise is then a floor.
  Rig rig = make_rig();
  rig.camera_cov = 1e-8 * Eigen::Matrix3d::Identity();
  const HandEyeCrlb several = hand_eye_crlb(crlb_input(rig));
  REQUIRE(several.valid);
  CHECK(several.translation_rms_mm < 1e-2);
  rig.end_to_base.resize(1);
  const HandEyeCrlb one = hand_eye_crlb(crlb_input(rig));
  REQUIRE(one.valid);
  CHECK(one.translation_rms_mm > rig.touch_sigma / 2);
}

TEST_CASE("CRLB: bad input names the field") {
  const auto points = axis_points(50.0);
  HandEyeCrlbInput in = one_capture(points, Eigen::Matrix3d::Identity(), 0.3);
  SECTION("capture index") {
    in.observations[2].capture = 3;
    const HandEyeCrlb b = hand_eye_crlb(in);
    CHECK_FALSE(b.valid);
    CHECK(b.error.find("observations[2].capture") != std::string::npos);
  }
  SECTION("covariance not positive definite") {
    in.observations[1].camera_covariance(2, 2) = -1.0;
    const HandEyeCrlb b = hand_eye_crlb(in);
    CHECK_FALSE(b.valid);
    CHECK(b.error.find("observations[1].camera_covariance") != std::string::npos);
  }
  SECTION("negative touch sigma") {
    in.touch_sigma_mm = -0.1;
    CHECK(hand_eye_crlb(in).error.find("touch_sigma_mm") != std::string::npos);
  }
  SECTION("collinear points leave the rotation about their line free") {
    in = one_capture({{0, 0, 0}, {10, 0, 0}, {20, 0, 0}}, Eigen::Matrix3d::Identity(), 0.3);
    const HandEyeCrlb b = hand_eye_crlb(in);
    CHECK_FALSE(b.valid);
    CHECK(b.error.find("singular") != std::string::npos);
  }
}

TEST_CASE("CRLB: ML on the synthetic generator approaches the bound; SVD does not beat it") {
  // Each seed draws its own capture poses, so the bound is averaged over the trials too:
  // E|err|² ≥ E[trace CRLB(geometry)].
  const int trials = 300;
  double bound_rot2 = 0, bound_trans2 = 0, ml_rot2 = 0, ml_trans2 = 0, svd_rot2 = 0, svd_trans2 = 0;
  for (int trial = 0; trial < trials; ++trial) {
    SyntheticHandEyeSpec spec;
    spec.seed = 1000 + static_cast<std::uint64_t>(trial);
    spec.camera_sigma_xy_mm = 0.4;
    spec.camera_sigma_z_mm = 1.5;
    spec.touch_sigma_mm = 0.3;
    const SyntheticHandEye syn = make_synthetic_hand_eye(spec);
    const std::vector<int> touched = spec.board.corner_indices();

    HandEyeCrlbInput bound_in;
    bound_in.camera_to_end = syn.camera_to_end;
    bound_in.end_to_base = syn.end_to_base;
    bound_in.touch_base = syn.touch_truth_mm;
    bound_in.touch_sigma_mm = spec.touch_sigma_mm;
    HandEyeMlInput ml_in;
    ml_in.end_to_base = syn.end_to_base;
    ml_in.touch_sigma_mm = spec.touch_sigma_mm;
    for (const TouchPoint& t : syn.problem.touch_points) ml_in.touch_measured.push_back(t.base);
    std::vector<Eigen::Vector3d> cam, end;
    for (int j = 0; j < static_cast<int>(syn.problem.captures.size()); ++j)
      for (const CapturePoint& p : syn.problem.captures[j].points) {
        const int k =
            static_cast<int>(std::find(touched.begin(), touched.end(), p.index) - touched.begin());
        REQUIRE(k < static_cast<int>(touched.size()));
        // The generator's noise model: σ_xy·d, σ_xy·d, σ_z·d² with d = true depth / 500 mm.
        const double d =
            (syn.camera_to_end.inverse() * (syn.end_to_base[j].inverse() * syn.touch_truth_mm[k]))
                .z() /
            500.0;
        const Eigen::Matrix3d cov =
            diagonal_covariance({spec.camera_sigma_xy_mm * d, spec.camera_sigma_xy_mm * d,
                                 spec.camera_sigma_z_mm * d * d});
        bound_in.observations.push_back({j, k, cov});
        ml_in.observations.push_back({j, k, p.camera, cov});
        cam.push_back(p.camera);
        end.push_back(syn.end_to_base[j].inverse() * ml_in.touch_measured[k]);
      }
    const HandEyeCrlb bound = hand_eye_crlb(bound_in);
    REQUIRE(bound.valid);
    bound_rot2 += std::pow(bound.rotation_rms_deg, 2);
    bound_trans2 += std::pow(bound.translation_rms_mm, 2);

    const HandEyeMlEstimate ml = hand_eye_ml_estimate(ml_in);
    REQUIRE(ml.ok);
    REQUIRE(ml.converged);
    const TransformError ml_err = transform_error(ml.camera_to_end, syn.camera_to_end);
    ml_rot2 += ml_err.rotation_deg * ml_err.rotation_deg;
    ml_trans2 += ml_err.translation_mm * ml_err.translation_mm;

    const RigidFit svd = fit_rigid_svd(cam, end);
    REQUIRE(svd.ok);
    const TransformError svd_err = transform_error(svd.camera_to_end, syn.camera_to_end);
    svd_rot2 += svd_err.rotation_deg * svd_err.rotation_deg;
    svd_trans2 += svd_err.translation_mm * svd_err.translation_mm;
  }
  const double rot_ratio = std::sqrt(ml_rot2 / bound_rot2);
  const double trans_ratio = std::sqrt(ml_trans2 / bound_trans2);
  const double svd_rot_ratio = std::sqrt(svd_rot2 / bound_rot2);
  const double svd_trans_ratio = std::sqrt(svd_trans2 / bound_trans2);
  INFO("bound RMS " << std::sqrt(bound_rot2 / trials) << " deg, "
                    << std::sqrt(bound_trans2 / trials) << " mm; ML/bound " << rot_ratio << ", "
                    << trans_ratio << "; SVD/bound " << svd_rot_ratio << ", " << svd_trans_ratio);
  // 300 trials of a 3-dof squared error: the RMS ratio is known to about ±3% (1σ).
  CHECK(trans_ratio == Approx(1.0).margin(0.1));
  CHECK(rot_ratio == Approx(1.0).margin(0.1));
  CHECK(svd_trans_ratio > 0.95);
  CHECK(svd_rot_ratio > 0.95);
}
