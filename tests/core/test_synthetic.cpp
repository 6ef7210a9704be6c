// The synthetic generator: its ground truth is self-consistent (noise-free data fit exactly), the
// geometry follows the spec, formats and units are honoured, the seed decides everything.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "handeye/core/correspondences.hpp"
#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

using namespace handeye;

namespace {

SyntheticHandEyeSpec noise_free(std::uint64_t seed) {
  SyntheticHandEyeSpec spec;
  spec.seed = seed;
  spec.camera_sigma_xy_mm = spec.camera_sigma_z_mm = spec.touch_sigma_mm = 0.0;
  return spec;
}

}  // namespace

TEST_CASE("noise-free synthetic data fit the ground truth exactly in every format") {
  for (RotationConvention rc : kAllRotationConventions) {
    for (LengthUnit lu : {LengthUnit::millimetre, LengthUnit::metre}) {
      for (AngleUnit au : {AngleUnit::degree, AngleUnit::radian}) {
        SyntheticHandEyeSpec spec = noise_free(3);
        spec.format = {rc, {lu, au}};
        const SyntheticHandEye s = make_synthetic_hand_eye(spec);
        INFO(to_string(rc) << " " << to_string(lu) << " " << to_string(au));
        REQUIRE(s.problem.captures.size() == 8);
        REQUIRE(s.problem.touch_points.size() == 4);
        for (const Capture& c : s.problem.captures) CHECK(c.pose.size() == pose_size(rc));
        const Correspondences c = build_correspondences(s.problem);
        REQUIRE(c.size() == 32);
        const RigidFit fit = fit_rigid_svd(c.camera, c.end);
        const TransformError e = transform_error(fit.camera_to_end, s.camera_to_end);
        CHECK(e.translation_mm < 1e-6);
        CHECK(e.rotation_deg < 1e-7);
      }
    }
  }
}

TEST_CASE("captures look at the board from the requested distances") {
  SyntheticHandEyeSpec spec = noise_free(9);
  spec.captures = 30;
  const SyntheticHandEye s = make_synthetic_hand_eye(spec);
  const Eigen::Vector2d lo = spec.board.extent_min(), hi = spec.board.extent_max();
  const Eigen::Vector3d centre =
      s.board_to_base * Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
  for (std::size_t j = 0; j < s.end_to_base.size(); ++j) {
    const Eigen::Isometry3d camera_to_base = s.end_to_base[j] * s.camera_to_end;
    const double d = (camera_to_base.translation() - centre).norm();
    CHECK(d >= 500.0 - 1e-9);
    CHECK(d <= 900.0 + 1e-9);
    for (const CapturePoint& p : s.problem.captures[j].points) CHECK(p.camera.z() > 300.0);
  }
  // Touch points are the four corners in the paper's order, exactly on the board.
  const auto corners = spec.board.corner_indices();
  for (std::size_t k = 0; k < corners.size(); ++k) {
    CHECK(s.problem.touch_points[k].index == corners[k]);
    CHECK((s.problem.touch_points[k].base - s.touch_truth_mm[k]).norm() < 1e-12);
  }
}

TEST_CASE("gross errors land on the named touch point only; the seed decides everything") {
  SyntheticHandEyeSpec spec = noise_free(4);
  const int last = spec.board.corner_indices()[3];
  spec.gross_errors_mm[last] = Eigen::Vector3d(10, 10, 10);
  const SyntheticHandEye s = make_synthetic_hand_eye(spec);
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector3d d = s.problem.touch_points[k].base - s.touch_truth_mm[k];
    CHECK((d - (k == 3 ? Eigen::Vector3d(10, 10, 10) : Eigen::Vector3d::Zero())).norm() < 1e-9);
  }
  spec.camera_sigma_z_mm = 1.0;
  const SyntheticHandEye a = make_synthetic_hand_eye(spec), b = make_synthetic_hand_eye(spec);
  CHECK(a.problem.captures[5].points[2].camera == b.problem.captures[5].points[2].camera);
  spec.seed = 5;
  const SyntheticHandEye c = make_synthetic_hand_eye(spec);
  CHECK(a.problem.captures[5].points[2].camera != c.problem.captures[5].points[2].camera);
}

TEST_CASE("camera noise is anisotropic and grows with distance") {
  SyntheticHandEyeSpec spec;
  spec.captures = 400;
  spec.touch_sigma_mm = 0.0;
  spec.camera_sigma_xy_mm = 0.3;
  spec.camera_sigma_z_mm = 1.0;
  const SyntheticHandEye s = make_synthetic_hand_eye(spec);
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  double near_sq = 0.0, far_sq = 0.0;
  int n = 0, near_n = 0, far_n = 0;
  for (std::size_t j = 0; j < s.end_to_base.size(); ++j) {
    const Eigen::Isometry3d base_to_camera = (s.end_to_base[j] * s.camera_to_end).inverse();
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d truth = base_to_camera * s.touch_truth_mm[k];
      const Eigen::Vector3d e = s.problem.captures[j].points[k].camera - truth;
      sum_sq += e.cwiseAbs2();
      ++n;
      (truth.z() < 650 ? near_sq : far_sq) += e.z() * e.z();
      ++(truth.z() < 650 ? near_n : far_n);
    }
  }
  const Eigen::Vector3d rms = (sum_sq / n).cwiseSqrt();
  CHECK(rms.z() > 2.5 * rms.x());
  CHECK(rms.z() > 2.5 * rms.y());
  CHECK(std::sqrt(far_sq / far_n) > 1.3 * std::sqrt(near_sq / near_n));
}

TEST_CASE("an unusable spec is refused naming the field") {
  SyntheticHandEyeSpec spec;
  spec.captures = 0;
  CHECK_THROWS_WITH(make_synthetic_hand_eye(spec), Catch::Contains("captures"));
  spec = {};
  spec.touch_indices = {0, 999};
  CHECK_THROWS_WITH(make_synthetic_hand_eye(spec), Catch::Contains("touch_indices"));
  spec = {};
  spec.gross_errors_mm[7] = Eigen::Vector3d::Ones();
  CHECK_THROWS_WITH(make_synthetic_hand_eye(spec), Catch::Contains("gross_errors_mm"));
}
