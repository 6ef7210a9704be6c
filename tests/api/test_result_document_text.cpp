// The daemon's result text (written without a JSON tree) is byte for byte what printing the
// result document's tree gives: same keys, order, numbers, escapes, nulls.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "handeye/api/problem_document.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "sample_documents.hpp"

using namespace handeye;
using namespace handeye::api;

namespace {

// Every field away from its default, numbers over many magnitudes (both notations of the
// printer: 1e-05, 0.001, 123456.0, 1e+20).
HandEyeResult random_result(std::mt19937& rng, PoseFormat format) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-8, 21);
  auto number = [&] { return u(rng) * std::pow(10.0, exponent(rng)); };
  HandEyeResult r;
  r.success = u(rng) > 0;
  r.method = SolverMethod::lm;
  r.format = format;
  r.camera_to_end.linear() =
      Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
          .toRotationMatrix();
  r.camera_to_end.translation() = Eigen::Vector3d(number(), number(), number());
  r.iterations = 123;
  r.converged = true;
  r.mean_abs_error = number();
  r.rms_error = number();
  r.axis_errors.x = {number(), number(), number()};
  r.axis_errors.z = {number(), -0.0, 0.0};
  for (int i = 0; i < 6; ++i) {
    // append, not operator+: GCC 12 warns falsely (-Wrestrict) on literal + string here.
    const std::string id = std::string("c").append(std::to_string(i));
    r.points.push_back({id, i - 2, Eigen::Vector3d(number(), number(), 0.0), number(), u(rng)});
    r.captures.push_back({id, number()});
  }
  r.suspect_touch_points = {-1, 0, 2147483647};
  r.uncertainty.available = true;
  r.uncertainty.translation = Eigen::Vector3d(number(), number(), number());
  r.uncertainty.rotation_norm_deg = number();
  r.diagnostics.push_back({Severity::info, "i", "plain", ""});
  return r;
}

void check_same_text(const HandEyeResult& r) {
  const std::string expected = result_document_to_json(r).dump();
  const std::string text = result_document_text(r);
  INFO(expected);
  CHECK(text == expected);
}

}  // namespace

TEST_CASE("result text equals the printed result tree, in every convention and unit") {
  std::mt19937 rng(17);
  for (RotationConvention c : kAllRotationConventions)
    for (LengthUnit length : {LengthUnit::millimetre, LengthUnit::metre})
      for (AngleUnit angle : {AngleUnit::degree, AngleUnit::radian})
        for (int trial = 0; trial < 5; ++trial)
          check_same_text(random_result(rng, {c, {length, angle}}));
}

TEST_CASE("result text equals the printed result tree for empty, failed and odd results") {
  check_same_text(HandEyeResult{});  // every default, empty arrays

  std::mt19937 rng(4);
  HandEyeResult failed = random_result(rng, {});
  failed.success = false;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  failed.rms_error = nan;
  failed.mean_abs_error = -inf;
  failed.points[1].residual = Eigen::Vector3d(nan, inf, 1.0);
  failed.uncertainty.rotation_deg = Eigen::Vector3d(nan, nan, nan);
  failed.camera_to_end.translation() = Eigen::Vector3d(nan, 0.0, 0.0);  // not a stat: printed null
  check_same_text(failed);

  // Strings the printer escapes: quotes, backslashes, control characters, non-ASCII UTF-8.
  HandEyeResult odd = random_result(rng, {});
  odd.points[0].capture = "quote \" backslash \\ tab \t newline \n bell \x07 del \x7f";
  odd.captures[0].capture = "pêche 桃 \xF0\x9F\x8D\x91";
  odd.diagnostics.push_back(
      {Severity::error, "code/with/slash", "message with \"quotes\"\r\n", "captures[0].id"});
  check_same_text(odd);
}

TEST_CASE("result text of a real solve equals the printed result tree") {
  const Parsed<ProblemDocument> doc = parse_problem_document(test::sample_problem_json());
  REQUIRE(doc.ok());
  for (SolverMethod m : kAllSolverMethods) {
    SolverOptions options = doc.value->options;
    options.method = m;
    INFO(to_string(m));
    check_same_text(solve(options, doc.value->problem));
  }
}
