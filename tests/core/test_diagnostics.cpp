// Every diagnostic code, triggered by a crafted problem or options; bad input never throws and
// never solves silently.
#include <catch2/catch.hpp>
#include <limits>

#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

using namespace handeye;

namespace {

SyntheticHandEye clean(std::uint64_t seed = 1, PoseFormat format = {}) {
  SyntheticHandEyeSpec spec;
  spec.seed = seed;
  spec.format = format;
  return make_synthetic_hand_eye(spec);
}

HandEyeResult solve_default(const HandEyeProblem& problem) {
  return solve(SolverOptions{}, problem);
}

const Diagnostic* find(const HandEyeResult& r, const std::string& code) {
  for (const Diagnostic& d : r.diagnostics)
    if (d.code == code) return &d;
  return nullptr;
}

}  // namespace

TEST_CASE("a clean problem gives no warnings in any format") {
  for (RotationConvention rc : kAllRotationConventions)
    for (LengthUnit lu : {LengthUnit::millimetre, LengthUnit::metre})
      for (AngleUnit au : {AngleUnit::degree, AngleUnit::radian})
        for (std::uint64_t seed : {1, 2, 3}) {
          const HandEyeResult r = solve_default(clean(seed, {rc, {lu, au}}).problem);
          INFO(to_string(rc) << " " << to_string(lu) << " " << to_string(au) << " " << seed);
          REQUIRE(r.success);
          for (const Diagnostic& d : r.diagnostics) CHECK(d.severity == Severity::info);
        }
}

TEST_CASE("too_few_points and collinear_points") {
  HandEyeProblem p = clean().problem;
  p.captures.resize(1);
  p.captures[0].points.resize(2);
  HandEyeResult r = solve_default(p);
  CHECK_FALSE(r.success);
  REQUIRE(find(r, "too_few_points"));
  CHECK(find(r, "too_few_points")->severity == Severity::error);

  // Three circles of the first row are on one line; seen from a single pose that leaves the
  // rotation about the line free. (From several poses the lines differ and the fit is fine.)
  SyntheticHandEyeSpec spec;
  spec.touch_indices = {0, 1, 2};
  spec.captures = 1;
  spec.camera_sigma_xy_mm = spec.camera_sigma_z_mm = spec.touch_sigma_mm = 0.0;
  r = solve_default(make_synthetic_hand_eye(spec).problem);
  CHECK_FALSE(r.success);
  REQUIRE(find(r, "collinear_points"));
  CHECK(find(r, "collinear_points")->severity == Severity::error);
  spec.captures = 8;
  spec.camera_sigma_z_mm = 1.0;
  CHECK(solve_default(make_synthetic_hand_eye(spec).problem).success);
}

TEST_CASE("non_finite names the field") {
  HandEyeProblem p = clean().problem;
  p.captures[2].points[0].camera[1] = std::numeric_limits<double>::quiet_NaN();
  p.touch_points[3].base[2] = std::numeric_limits<double>::infinity();
  p.captures[5].pose[4] = std::numeric_limits<double>::quiet_NaN();
  const HandEyeResult r = solve_default(p);
  CHECK_FALSE(r.success);
  std::vector<std::string> fields;
  for (const Diagnostic& d : r.diagnostics)
    if (d.code == "non_finite") fields.push_back(d.field);
  CHECK(fields == std::vector<std::string>{"touch_points[3].base[2]",
                                           "captures[2].points[0].camera[1]",
                                           "captures[5].pose[4]"});
}

TEST_CASE("a stated sigma or covariance that is not a variance is an error naming the field") {
  SyntheticHandEyeSpec spec;
  spec.state_noise = true;
  HandEyeProblem p = make_synthetic_hand_eye(spec).problem;
  REQUIRE(solve_default(p).success);
  p.touch_points[1].sigma = 0.0;
  (*p.captures[3].points[2].covariance)(0, 1) = 0.5;  // not symmetric
  (*p.captures[4].points[0].covariance)(2, 2) = -1.0;
  (*p.captures[6].points[1].covariance)(1, 1) = std::numeric_limits<double>::quiet_NaN();
  const HandEyeResult r = solve_default(p);
  CHECK_FALSE(r.success);
  std::vector<std::string> fields;
  for (const Diagnostic& d : r.diagnostics)
    if (d.severity == Severity::error) fields.push_back(d.code + " " + d.field);
  CHECK(fields == std::vector<std::string>{"invalid_sigma touch_points[1].sigma",
                                           "invalid_covariance captures[3].points[2].covariance",
                                           "invalid_covariance captures[4].points[0].covariance",
                                           "non_finite captures[6].points[1].covariance"});
}

TEST_CASE("missing_touch_point warns and leaves the point out") {
  HandEyeProblem p = clean().problem;
  p.captures[1].points.push_back({7, Eigen::Vector3d(1, 2, 600), std::nullopt});
  const HandEyeResult r = solve_default(p);
  REQUIRE(r.success);
  const Diagnostic* d = find(r, "missing_touch_point");
  REQUIRE(d);
  CHECK(d->severity == Severity::warning);
  CHECK(d->field == "captures[1].points[4].index");
  CHECK(r.points.size() == 32);
}

TEST_CASE("duplicates, pose length and quaternion norm are errors") {
  HandEyeProblem p = clean().problem;
  p.touch_points[1].index = p.touch_points[0].index;
  HandEyeResult r = solve_default(p);
  CHECK_FALSE(r.success);
  REQUIRE(find(r, "duplicate_touch_point"));
  CHECK(find(r, "duplicate_touch_point")->field == "touch_points[1].index");

  p = clean().problem;
  p.captures[3].points[2].index = p.captures[3].points[0].index;
  r = solve_default(p);
  REQUIRE(find(r, "duplicate_capture_point"));
  CHECK(find(r, "duplicate_capture_point")->field == "captures[3].points[2].index");

  p = clean().problem;
  p.captures[4].id = p.captures[0].id;
  r = solve_default(p);
  REQUIRE(find(r, "duplicate_capture_id"));
  CHECK(find(r, "duplicate_capture_id")->field == "captures[4].id");

  p = clean().problem;
  p.captures[6].pose.pop_back();
  r = solve_default(p);
  CHECK_FALSE(r.success);
  REQUIRE(find(r, "wrong_pose_length"));
  CHECK(find(r, "wrong_pose_length")->field == "captures[6].pose");

  PoseFormat q;
  q.rotation = RotationConvention::quaternion;
  p = clean(1, q).problem;
  for (int a = 3; a < 7; ++a) p.captures[2].pose[a] *= 1.1;
  r = solve_default(p);
  CHECK_FALSE(r.success);
  REQUIRE(find(r, "non_unit_quaternion"));
  CHECK(find(r, "non_unit_quaternion")->field == "captures[2].pose");
  // Printed with few decimals the norm is off by ~1e-5: that is rounding, not an error.
  p = clean(1, q).problem;
  for (int a = 3; a < 7; ++a) p.captures[2].pose[a] *= 1.00001;
  CHECK(solve_default(p).success);
}

TEST_CASE("single_pose and few_captures") {
  HandEyeProblem p = clean().problem;
  for (std::size_t j = 1; j < p.captures.size(); ++j) {
    const std::string id = p.captures[j].id;
    p.captures[j] = p.captures[0];
    p.captures[j].id = id;
  }
  HandEyeResult r = solve_default(p);
  REQUIRE(r.success);
  REQUIRE(find(r, "single_pose"));
  CHECK(find(r, "single_pose")->severity == Severity::warning);

  p = clean().problem;
  p.captures.resize(3);
  r = solve_default(p);
  REQUIRE(r.success);
  REQUIRE(find(r, "few_captures"));
  CHECK(find(r, "few_captures")->severity == Severity::info);
}

TEST_CASE("rotation_convention_mismatch names the better convention and both RMS") {
  PoseFormat truth;
  truth.rotation = RotationConvention::rz_ry_rx;
  HandEyeProblem p = clean(4, truth).problem;
  p.format.rotation = RotationConvention::rx_ry_rz;  // declared wrong
  HandEyeResult r = solve_default(p);
  REQUIRE(r.success);
  const Diagnostic* d = find(r, "rotation_convention_mismatch");
  REQUIRE(d);
  CHECK(d->severity == Severity::warning);
  CHECK_THAT(d->message, Catch::Contains("Rz*Ry*Rx in deg"));
  CHECK_THAT(d->message, Catch::Contains("Rx*Ry*Rz in deg"));
  CHECK_THAT(d->message, Catch::Contains("RMS"));

  truth = {};
  truth.units.angle = AngleUnit::radian;
  p = clean(4, truth).problem;
  p.format.units.angle = AngleUnit::degree;  // radians read as degrees
  r = solve_default(p);
  REQUIRE(find(r, "rotation_convention_mismatch"));
  CHECK_THAT(find(r, "rotation_convention_mismatch")->message, Catch::Contains("in rad"));
}

TEST_CASE("length_unit_mismatch for camera points in the other unit") {
  HandEyeProblem p = clean(5).problem;
  for (Capture& c : p.captures)
    for (CapturePoint& cp : c.points) cp.camera *= 0.001;  // the camera said metres
  const HandEyeResult r = solve_default(p);
  const Diagnostic* d = find(r, "length_unit_mismatch");
  REQUIRE(d);
  CHECK_THAT(d->message, Catch::Contains("camera points x1000"));

  p = clean(5).problem;
  for (TouchPoint& t : p.touch_points) t.base *= 0.001;
  for (Capture& c : p.captures)
    for (int a = 0; a < 3; ++a) c.pose[a] *= 0.001;  // the robot said metres
  REQUIRE(find(solve_default(p), "length_unit_mismatch"));
}

TEST_CASE("not_converged when IRLS runs out of iterations") {
  SolverOptions options;
  options.method = SolverMethod::danish_svd;
  options.max_iterations = 1;
  const HandEyeResult r = solve(options, clean(7).problem);
  REQUIRE(r.success);
  CHECK_FALSE(r.converged);
  REQUIRE(find(r, "not_converged"));
  CHECK(find(r, "not_converged")->field == "solver.max_iterations");
}

TEST_CASE("invalid options name their field") {
  const HandEyeProblem p = clean().problem;
  auto field_of = [&](SolverOptions o) {
    const HandEyeResult r = solve(o, p);
    CHECK_FALSE(r.success);
    const Diagnostic* d = find(r, "invalid_option");
    return d ? d->field : std::string("none");
  };
  SolverOptions o;
  o.max_iterations = 0;
  CHECK(field_of(o) == "solver.max_iterations");
  o = {};
  o.tolerance = 0.0;
  CHECK(field_of(o) == "solver.tolerance");
  o = {};
  o.tolerance = std::numeric_limits<double>::quiet_NaN();
  CHECK(field_of(o) == "solver.tolerance");
  o = {};
  o.screening_alpha = 1.0;
  CHECK(field_of(o) == "solver.screening_alpha");
  o = {};
  o.min_inlier_touch_points = 2;
  CHECK(field_of(o) == "solver.min_inlier_touch_points");
  o = {};
  o.lm_loss_scale = -1.0;
  CHECK(field_of(o) == "solver.lm_loss_scale");
  o = {};
  o.weight = WeightFunction{WeightKind::danish, -2.0, 0.0};
  CHECK(field_of(o) == "solver.weight.k0");
  o = {};
  o.weight = WeightFunction{WeightKind::igg3, 1.5, 1.0};
  CHECK(field_of(o) == "solver.weight.k1");
}
