// The robust method's joint refinement (joint_refinement.hpp): with the noise stated in the problem
// (capture point covariances, touch σ) it must reach the Cramér-Rao bound of the same geometry
// (hand_eye_crlb.hpp, an independent computation), find gross touch and camera errors, and cope
// with a stated camera covariance that is too optimistic.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "handeye/core/hand_eye_crlb.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/joint_refinement.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

using namespace handeye;

namespace {

// A TOF-like rig: the camera's range noise 10x its lateral noise, touches at 0.3 mm.
SyntheticHandEyeSpec tof_spec(std::uint64_t seed) {
  SyntheticHandEyeSpec spec;
  spec.seed = seed;
  spec.camera_sigma_xy_mm = 0.05;
  spec.camera_sigma_z_mm = 0.5;
  spec.touch_sigma_mm = 0.3;
  spec.state_noise = true;
  return spec;
}

// The bound of the generated geometry, from the truth and the covariances the problem states.
HandEyeCrlb bound_of(const SyntheticHandEye& syn, double touch_sigma_mm) {
  HandEyeCrlbInput in;
  in.camera_to_end = syn.camera_to_end;
  in.end_to_base = syn.end_to_base;
  in.touch_base = syn.touch_truth_mm;
  in.touch_sigma_mm = touch_sigma_mm;
  for (std::size_t j = 0; j < syn.problem.captures.size(); ++j)
    for (const CapturePoint& p : syn.problem.captures[j].points) {
      int k = 0;
      while (syn.problem.touch_points[static_cast<std::size_t>(k)].index != p.index) ++k;
      in.observations.push_back({static_cast<int>(j), k, *p.covariance});
    }
  return hand_eye_crlb(in);
}

SolverOptions robust(bool refine) {
  SolverOptions o;
  o.method = SolverMethod::robust;
  o.check_conventions = false;
  o.joint_refinement = refine;
  return o;
}

struct Rms {
  double rot2 = 0, trans2 = 0;
  void add(const TransformError& e) {
    rot2 += e.rotation_deg * e.rotation_deg;
    trans2 += e.translation_mm * e.translation_mm;
  }
};

}  // namespace

TEST_CASE("joint refinement: with the noise stated, robust reaches the Cramér-Rao bound") {
  const int trials = 200;
  Rms bound, refined, plain;
  for (int t = 0; t < trials; ++t) {
    const SyntheticHandEyeSpec spec = tof_spec(5000 + static_cast<std::uint64_t>(t));
    const SyntheticHandEye syn = make_synthetic_hand_eye(spec);
    const HandEyeCrlb b = bound_of(syn, spec.touch_sigma_mm);
    REQUIRE(b.valid);
    bound.rot2 += b.rotation_rms_deg * b.rotation_rms_deg;
    bound.trans2 += b.translation_rms_mm * b.translation_rms_mm;
    const HandEyeResult r = solve(robust(true), syn.problem);
    REQUIRE(r.success);
    CHECK(r.suspect_touch_points.empty());
    refined.add(transform_error(r.camera_to_end, syn.camera_to_end));
    const HandEyeResult p = solve(robust(false), syn.problem);
    REQUIRE(p.success);
    plain.add(transform_error(p.camera_to_end, syn.camera_to_end));
  }
  const double rot = std::sqrt(refined.rot2 / bound.rot2);
  const double trans = std::sqrt(refined.trans2 / bound.trans2);
  const double plain_rot = std::sqrt(plain.rot2 / bound.rot2);
  const double plain_trans = std::sqrt(plain.trans2 / bound.trans2);
  INFO("refined/bound " << rot << " (rot), " << trans << " (trans); without refinement "
                        << plain_rot << ", " << plain_trans);
  // 200 trials: the RMS ratio is known to about ±4 % (1σ).
  CHECK(rot < 1.12);
  CHECK(trans < 1.12);
  CHECK(rot > 0.9);
  CHECK(trans > 0.9);
  // The point-pair fit weighs x, y and z alike: clearly worse on this anisotropic noise.
  CHECK(plain_trans > 1.3 * trans);
  CHECK(plain_rot > 1.3 * rot);
}

TEST_CASE("joint refinement: a gross touch error is named and costs its prior only") {
  const std::vector<int> corners = BoardSpec{}.corner_indices();
  int named = 0;
  Rms clean, gross;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    SyntheticHandEyeSpec spec = tof_spec(7000 + static_cast<std::uint64_t>(t));
    const SyntheticHandEye base = make_synthetic_hand_eye(spec);
    spec.gross_errors_mm = {{corners[3], Eigen::Vector3d(10, 10, 10)}};
    const SyntheticHandEye bad = make_synthetic_hand_eye(spec);
    const HandEyeResult r = solve(robust(true), bad.problem);
    REQUIRE(r.success);
    named += r.suspect_touch_points == std::vector<int>{corners[3]};
    gross.add(transform_error(r.camera_to_end, bad.camera_to_end));
    const HandEyeResult c = solve(robust(true), base.problem);
    REQUIRE(c.success);
    clean.add(transform_error(c.camera_to_end, base.camera_to_end));
    // The bad touch's camera points keep their weight in the fit: only its prior is dropped, so
    // they report a low combined weight, and the other touches' points a full one.
    for (const PointResidual& p : r.points)
      if (p.index != corners[3]) CHECK(p.weight > 0.5);
  }
  CHECK(named == trials);
  // Three good touches and the camera points of all four: a little worse than clean, not 10 mm.
  INFO("RMS translation clean " << std::sqrt(clean.trans2 / trials) << " mm, gross "
                                << std::sqrt(gross.trans2 / trials) << " mm");
  CHECK(std::sqrt(gross.trans2 / trials) < 1.5 * std::sqrt(clean.trans2 / trials));
}

TEST_CASE("joint refinement: a gross camera point is down-weighted alone") {
  const SyntheticHandEyeSpec spec = tof_spec(42);
  SyntheticHandEye syn = make_synthetic_hand_eye(spec);
  const HandEyeResult clean = solve(robust(true), syn.problem);
  REQUIRE(clean.success);
  syn.problem.captures[2].points[1].camera += Eigen::Vector3d(0, 0, 15);  // a depth outlier
  const HandEyeResult r = solve(robust(true), syn.problem);
  REQUIRE(r.success);
  for (const PointResidual& p : r.points) {
    const bool outlier = p.capture == syn.problem.captures[2].id &&
                         p.index == syn.problem.captures[2].points[1].index;
    CHECK((outlier ? p.weight < 0.01 : p.weight > 0.5));
  }
  CHECK(r.suspect_touch_points.empty());
  const TransformError e = transform_error(r.camera_to_end, clean.camera_to_end);
  CHECK(e.translation_mm < 0.05);
}

TEST_CASE("joint refinement: an optimistic camera covariance is scaled up, not trusted") {
  const SyntheticHandEyeSpec spec = tof_spec(9);
  const SyntheticHandEye syn = make_synthetic_hand_eye(spec);
  const HandEyeResult right = solve(robust(true), syn.problem);
  HandEyeProblem optimistic = syn.problem;
  for (Capture& c : optimistic.captures)
    for (CapturePoint& p : c.points) *p.covariance /= 16.0;  // σ stated 4x too small
  const HandEyeResult r = solve(robust(true), optimistic);
  REQUIRE(right.success);
  REQUIRE(r.success);
  // Without the variance factor most points would lie beyond k0 and be down-weighted.
  int kept = 0;
  for (const PointResidual& p : r.points) kept += p.weight > 0.5;
  CHECK(kept == static_cast<int>(r.points.size()));
  CHECK(transform_error(r.camera_to_end, syn.camera_to_end).translation_mm <
        3.0 * right.uncertainty.translation_norm + 0.2);

  // The factor itself, from the refinement directly: about 16 (the median of 32 χ² values).
  const Correspondences c = build_correspondences(optimistic);
  JointRefinementInput in;
  in.correspondences = &c;
  in.initial = right.camera_to_end;
  for (const Capture& cap : optimistic.captures)
    for (const CapturePoint& p : cap.points) in.camera_covariance.push_back(*p.covariance);
  in.touch_sigma_mm.assign(c.touch_base.size(), spec.touch_sigma_mm);
  const JointRefinement j = refine_jointly(in);
  REQUIRE(j.ok);
  CHECK(j.variance_factor > 8.0);
  CHECK(j.variance_factor < 32.0);
}

TEST_CASE("joint refinement: the uncertainty it reports matches the bound") {
  const SyntheticHandEyeSpec spec = tof_spec(11);
  const SyntheticHandEye syn = make_synthetic_hand_eye(spec);
  const HandEyeResult r = solve(robust(true), syn.problem);
  REQUIRE(r.success);
  REQUIRE(r.uncertainty.available);
  const HandEyeCrlb b = bound_of(syn, spec.touch_sigma_mm);
  // The covariance at the estimate instead of at the truth: equal to well within 10 %.
  CHECK(r.uncertainty.translation_norm == Approx(b.translation_rms_mm).epsilon(0.1));
  CHECK(r.uncertainty.rotation_norm_deg == Approx(b.rotation_rms_deg).epsilon(0.1));
}

TEST_CASE("joint refinement: off without the noise stated, or when switched off") {
  SyntheticHandEyeSpec spec = tof_spec(3);
  const SyntheticHandEye stated = make_synthetic_hand_eye(spec);
  HandEyeProblem partial = stated.problem;
  partial.touch_points[0].sigma.reset();  // one touch without σ: no refinement
  const HandEyeResult a = solve(robust(true), partial);
  const HandEyeResult b = solve(robust(false), stated.problem);
  REQUIRE(a.success);
  REQUIRE(b.success);
  CHECK(a.camera_to_end.matrix() == b.camera_to_end.matrix());
  const HandEyeResult c = solve(robust(true), stated.problem);
  CHECK(!(c.camera_to_end.matrix() == b.camera_to_end.matrix()));
}
