// solve() end to end on synthetic problems with ground truth: every method, exact data, agreement
// between independent methods, metrics against their definitions, units, conventions, and the
// uncertainty against the spread it predicts.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "handeye/core/correspondences.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/pose.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

using namespace handeye;

namespace {

HandEyeResult run(SolverMethod method, const HandEyeProblem& problem) {
  SolverOptions options;
  options.method = method;
  return solve(options, problem);
}

Eigen::Isometry3d in_mm(const HandEyeResult& r) {
  Eigen::Isometry3d x = r.camera_to_end;
  x.translation() *= millimetres_per(r.format.units.length);
  return x;
}

}  // namespace

TEST_CASE("every method recovers exact data exactly") {
  SyntheticHandEyeSpec spec;
  spec.seed = 2;
  spec.camera_sigma_xy_mm = spec.camera_sigma_z_mm = spec.touch_sigma_mm = 0.0;
  const SyntheticHandEye s = make_synthetic_hand_eye(spec);
  for (SolverMethod m : kAllSolverMethods) {
    INFO(to_string(m));
    const HandEyeResult r = run(m, s.problem);
    REQUIRE(r.success);
    const TransformError e = transform_error(in_mm(r), s.camera_to_end);
    CHECK(e.translation_mm < 1e-6);
    CHECK(e.rotation_deg < 1e-6);
    CHECK(r.mean_abs_error < 1e-6);
    CHECK(r.converged);
    CHECK(r.suspect_touch_points.empty());
  }
}

TEST_CASE("every method lands near the truth on noisy clean data") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SyntheticHandEyeSpec spec;
    spec.seed = seed;
    const SyntheticHandEye s = make_synthetic_hand_eye(spec);
    for (SolverMethod m : kAllSolverMethods) {
      INFO(to_string(m) << " seed " << seed);
      const HandEyeResult r = run(m, s.problem);
      REQUIRE(r.success);
      const TransformError e = transform_error(in_mm(r), s.camera_to_end);
      CHECK(e.translation_mm < 6.0);  // camera z noise is 1-3 mm at 0.5-0.9 m
      CHECK(e.rotation_deg < 0.5);
      CHECK(r.iterations >= 1);
    }
  }
}

TEST_CASE("metrics follow their definitions") {
  SyntheticHandEyeSpec spec;
  spec.seed = 6;
  const SyntheticHandEye s = make_synthetic_hand_eye(spec);
  const HandEyeResult r = run(SolverMethod::danish_svd, s.problem);
  REQUIRE(r.success);
  REQUIRE(r.points.size() == 32);
  double sum = 0.0, sum_sq = 0.0, zmax = 0.0, zmin = 1e300, zsum = 0.0;
  const Eigen::Isometry3d x = in_mm(r);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointResidual& p = r.points[i];
    // Recompute formula (17) independently from the problem document.
    const Capture& c = s.problem.captures[i / 4];
    REQUIRE(p.capture == c.id);
    const Eigen::Isometry3d end_to_base = pose_to_transform(c.pose, s.problem.format);
    const TouchPoint* t = nullptr;
    for (const TouchPoint& tp : s.problem.touch_points)
      if (tp.index == p.index) t = &tp;
    REQUIRE(t);
    Eigen::Vector3d cam = Eigen::Vector3d::Zero();
    for (const CapturePoint& cp : c.points)
      if (cp.index == p.index) cam = cp.camera;
    const Eigen::Vector3d e = end_to_base.inverse() * t->base - x * cam;
    CHECK((p.residual - e).norm() < 1e-9);
    CHECK(p.error == Approx(e.norm()));
    CHECK(p.weight >= 0.0);
    CHECK(p.weight <= 1.0);
    sum += p.error;
    sum_sq += p.error * p.error;
    zmax = std::max(zmax, std::abs(e.z()));
    zmin = std::min(zmin, std::abs(e.z()));
    zsum += std::abs(e.z());
  }
  CHECK(r.mean_abs_error == Approx(sum / 32));
  CHECK(r.rms_error == Approx(std::sqrt(sum_sq / 32)));
  CHECK(r.axis_errors.z.max == Approx(zmax));
  CHECK(r.axis_errors.z.min == Approx(zmin));
  CHECK(r.axis_errors.z.mean == Approx(zsum / 32));
  REQUIRE(r.captures.size() == 8);
  double capture_mean = 0.0;
  for (std::size_t i = 0; i < 4; ++i) capture_mean += r.points[4 + i].error / 4;
  CHECK(r.captures[1].capture == "c1");
  CHECK(r.captures[1].mean_abs_error == Approx(capture_mean));
}

TEST_CASE("lm without loss agrees with the SVD; danish-dq agrees with danish-svd") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SyntheticHandEyeSpec spec;
    spec.seed = seed;
    spec.captures = 10;
    const SyntheticHandEye s = make_synthetic_hand_eye(spec);
    SolverOptions lm;
    lm.method = SolverMethod::lm;
    lm.lm_loss = LmLoss::none;
    const HandEyeResult a = solve(lm, s.problem), b = run(SolverMethod::svd, s.problem);
    REQUIRE(a.success);
    const TransformError e = transform_error(a.camera_to_end, b.camera_to_end);
    CHECK(e.translation_mm < 1e-6);
    CHECK(e.rotation_deg < 1e-7);
    const HandEyeResult dq = run(SolverMethod::danish_dq, s.problem);
    const HandEyeResult sv = run(SolverMethod::danish_svd, s.problem);
    CHECK(transform_error(dq.camera_to_end, sv.camera_to_end).translation_mm < 1e-6);
    CHECK(dq.iterations == sv.iterations);
  }
}

TEST_CASE("the same problem in metres and millimetres gives the same transform up to scale") {
  SyntheticHandEyeSpec spec;
  spec.seed = 12;
  spec.format.units.length = LengthUnit::millimetre;
  const SyntheticHandEye mm = make_synthetic_hand_eye(spec);
  spec.format.units.length = LengthUnit::metre;
  const SyntheticHandEye m = make_synthetic_hand_eye(spec);
  for (SolverMethod method : kAllSolverMethods) {
    INFO(to_string(method));
    const HandEyeResult a = run(method, mm.problem), b = run(method, m.problem);
    REQUIRE(a.success);
    REQUIRE(b.success);
    CHECK((a.camera_to_end.translation() - 1000.0 * b.camera_to_end.translation()).norm() < 1e-6);
    CHECK(rotation_angle_between(a.camera_to_end.linear(), b.camera_to_end.linear()) < 1e-9);
    CHECK(a.mean_abs_error == Approx(1000.0 * b.mean_abs_error).epsilon(1e-9));
    CHECK(a.uncertainty.translation_norm ==
          Approx(1000.0 * b.uncertainty.translation_norm).epsilon(1e-9));
    CHECK(a.uncertainty.rotation_norm_deg == Approx(b.uncertainty.rotation_norm_deg).epsilon(1e-9));
  }
}

TEST_CASE("every pose convention gives the same answer") {
  SyntheticHandEyeSpec spec;
  spec.seed = 21;
  const HandEyeResult reference = run(SolverMethod::robust, make_synthetic_hand_eye(spec).problem);
  for (RotationConvention rc : kAllRotationConventions)
    for (AngleUnit au : {AngleUnit::degree, AngleUnit::radian}) {
      spec.format = {rc, {LengthUnit::millimetre, au}};
      const HandEyeResult r = run(SolverMethod::robust, make_synthetic_hand_eye(spec).problem);
      INFO(to_string(rc));
      REQUIRE(r.success);
      CHECK(transform_error(r.camera_to_end, reference.camera_to_end).translation_mm < 1e-6);
      for (const Diagnostic& d : r.diagnostics) CHECK(d.severity == Severity::info);
    }
}

TEST_CASE("predicted 1-sigma matches the spread over repeated noise") {
  // Same geometry, fresh noise: the RMS error against the truth should match the mean predicted
  // sigma. No touch noise: the prediction assumes independent residuals.
  SyntheticHandEyeSpec spec;
  spec.touch_sigma_mm = 0.0;
  spec.captures = 10;
  spec.camera_sigma_xy_mm = 0.5;
  spec.camera_sigma_z_mm = 0.5;  // near-isotropic: the covariance uses one s²
  Eigen::Vector3d sq_t = Eigen::Vector3d::Zero(), sq_r = Eigen::Vector3d::Zero();
  Eigen::Vector3d pred_t = Eigen::Vector3d::Zero(), pred_r = Eigen::Vector3d::Zero();
  const int trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    spec.seed = 1000 + trial;
    const SyntheticHandEye s = make_synthetic_hand_eye(spec);
    const HandEyeResult r = run(SolverMethod::svd, s.problem);
    REQUIRE(r.uncertainty.available);
    const Eigen::Vector3d dt = r.camera_to_end.translation() - s.camera_to_end.translation();
    const Eigen::AngleAxisd da(r.camera_to_end.linear() * s.camera_to_end.linear().transpose());
    const Eigen::Vector3d dr = da.angle() * da.axis() * 180.0 / std::numbers::pi;  // end frame
    sq_t += dt.cwiseAbs2();
    sq_r += dr.cwiseAbs2();
    pred_t += r.uncertainty.translation.cwiseAbs2();
    pred_r += r.uncertainty.rotation_deg.cwiseAbs2();
  }
  for (int a = 0; a < 3; ++a) {
    INFO("axis " << a << ": actual " << std::sqrt(sq_t[a] / trials) << " mm vs predicted "
                 << std::sqrt(pred_t[a] / trials) << "; actual " << std::sqrt(sq_r[a] / trials)
                 << " deg vs " << std::sqrt(pred_r[a] / trials));
    const double ratio_t = std::sqrt(sq_t[a] / pred_t[a]), ratio_r = std::sqrt(sq_r[a] / pred_r[a]);
    CHECK(ratio_t > 0.75);
    CHECK(ratio_t < 1.33);
    CHECK(ratio_r > 0.75);
    CHECK(ratio_r < 1.33);
  }
}

TEST_CASE("weight override and report") {
  SyntheticHandEyeSpec spec;
  spec.seed = 30;
  spec.gross_errors_mm[spec.board.corner_indices()[2]] = Eigen::Vector3d(0, 12, 0);
  const SyntheticHandEye s = make_synthetic_hand_eye(spec);
  SolverOptions options;
  options.method = SolverMethod::danish_svd;
  options.weight = WeightFunction::standard(WeightKind::tukey);
  const HandEyeResult r = solve(options, s.problem);
  REQUIRE(r.success);
  const HandEyeResult robust = run(SolverMethod::robust, s.problem);
  const std::string text = report(robust);
  CHECK_THAT(text, Catch::Contains("robust"));
  CHECK_THAT(text, Catch::Contains("camera_to_end"));
  CHECK_THAT(text, Catch::Contains("suspect touch points: " +
                                   std::to_string(spec.board.corner_indices()[2])));
  CHECK_THAT(text, Catch::Contains("|E_z|"));
  CHECK_THAT(text, Catch::Contains("1-sigma"));
}

TEST_CASE("TouchPointLookup finds the first touch point of an index, direct table or sorted") {
  std::mt19937 rng(5);
  // Small non-negative indices (direct table), and sets with a negative or a huge index (sorted).
  for (int range : {50, -50, 100000}) {
    for (int trial = 0; trial < 200; ++trial) {
      std::uniform_int_distribution<int> index(range < 0 ? range : 0, std::abs(range));
      std::vector<TouchPoint> touch(1 + trial % 9);
      for (TouchPoint& t : touch) t.index = index(rng);  // repeats happen: the first one counts
      if (range == 100000) touch[0].index = 100000;
      const TouchPointLookup lookup(touch);
      for (int probe = -60; probe <= 60; ++probe) {
        const int q = range == 100000 && probe == 60 ? 100000 : probe;
        int expected = -1;  // a plain linear search
        for (std::size_t k = 0; k < touch.size() && expected < 0; ++k)
          if (touch[k].index == q) expected = static_cast<int>(k);
        REQUIRE(lookup.find(q) == expected);
      }
      for (std::size_t k = 0; k < touch.size(); ++k) REQUIRE(lookup.find(touch[k].index) >= 0);
    }
  }
}

TEST_CASE("duplicate capture points and ids are found in any order, against a pairwise search") {
  std::mt19937 rng(9);
  SyntheticHandEyeSpec spec;
  spec.captures = 6;
  const HandEyeProblem base = make_synthetic_hand_eye(spec).problem;
  for (int trial = 0; trial < 300; ++trial) {
    HandEyeProblem p = base;
    std::uniform_int_distribution<int> small(0, 5);
    for (Capture& c : p.captures) {
      std::shuffle(c.points.begin(), c.points.end(), rng);                      // ascending, or not
      if (small(rng) == 0) c.points[3].index = c.points[small(rng) % 3].index;  // a repeat
      if (small(rng) == 0) c.id = p.captures[0].id;
    }
    if (trial % 2 == 0) std::shuffle(p.captures.begin(), p.captures.end(), rng);
    std::vector<std::string> expected;  // a plain pairwise search: the later occurrence is named
    for (std::size_t j = 0; j < p.captures.size(); ++j) {
      for (std::size_t k = 0; k < j; ++k)
        if (p.captures[k].id == p.captures[j].id) {
          expected.push_back("captures[" + std::to_string(j) + "].id");
          break;
        }
      const auto& points = p.captures[j].points;
      for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t k = 0; k < i; ++k)
          if (points[k].index == points[i].index) {
            expected.push_back("captures[" + std::to_string(j) + "].points[" + std::to_string(i) +
                               "].index");
            break;
          }
    }
    std::vector<std::string> found;
    for (const Diagnostic& d : solve(SolverOptions{}, p).diagnostics)
      if (d.code == "duplicate_capture_point" || d.code == "duplicate_capture_id")
        found.push_back(d.field);
    std::sort(expected.begin(), expected.end());
    std::sort(found.begin(), found.end());
    REQUIRE(found == expected);
  }
}
