// The paper's protocol (4 touch points, m = 8 captures) with its gross errors: the default method
// must find a wrong touch point and only it, and stay quiet on clean data.
#include <catch2/catch.hpp>

#include "handeye/core/correspondences.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"
#include "handeye/core/touch_point_screening.hpp"

using namespace handeye;

namespace {

SyntheticHandEye paper_problem(std::uint64_t seed, const std::map<int, Eigen::Vector3d>& gross) {
  SyntheticHandEyeSpec spec;
  spec.seed = seed;
  spec.captures = 8;
  spec.gross_errors_mm = gross;
  return make_synthetic_hand_eye(spec);
}

HandEyeResult run(SolverMethod method, const HandEyeProblem& problem) {
  SolverOptions options;
  options.method = method;
  return solve(options, problem);
}

}  // namespace

TEST_CASE("chi-square(3) quantiles match tabulated values") {
  CHECK(chi_square3_quantile(0.05) == Approx(7.8147).epsilon(1e-4));
  CHECK(chi_square3_quantile(0.01) == Approx(11.3449).epsilon(1e-4));
  CHECK(chi_square3_quantile(1e-4) == Approx(21.108).epsilon(1e-4));
}

TEST_CASE("robust names a 10 mm wrong touch point, and only it, and beats svd") {
  const std::vector<int> corners = BoardSpec{}.corner_indices();
  int clearly_better = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SyntheticHandEye s = paper_problem(seed, {{corners[3], Eigen::Vector3d(10, 10, 10)}});
    const HandEyeResult robust = run(SolverMethod::robust, s.problem);
    const HandEyeResult svd = run(SolverMethod::svd, s.problem);
    REQUIRE(robust.success);
    REQUIRE(svd.success);
    const TransformError er = transform_error(robust.camera_to_end, s.camera_to_end);
    const TransformError es = transform_error(svd.camera_to_end, s.camera_to_end);
    INFO("seed " << seed << ": robust " << er.translation_mm << " mm " << er.rotation_deg
                 << " deg, svd " << es.translation_mm << " mm " << es.rotation_deg << " deg");
    CHECK(robust.suspect_touch_points == std::vector<int>{corners[3]});
    CHECK(er.translation_mm < es.translation_mm);
    if (er.translation_mm < 0.5 * es.translation_mm) ++clearly_better;
  }
  CHECK(clearly_better >= 9);
}

TEST_CASE("robust names no suspect on clean data, and costs no accuracy there") {
  int named = 0;
  double sum_robust = 0.0, sum_svd = 0.0;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    const SyntheticHandEye s = paper_problem(seed, {});
    const HandEyeResult r = run(SolverMethod::robust, s.problem);
    REQUIRE(r.success);
    INFO("seed " << seed);
    CHECK(r.suspect_touch_points.empty());
    named += r.suspect_touch_points.empty() ? 0 : 1;
    sum_robust += transform_error(r.camera_to_end, s.camera_to_end).translation_mm;
    sum_svd += transform_error(run(SolverMethod::svd, s.problem).camera_to_end, s.camera_to_end)
                   .translation_mm;
  }
  CHECK(named == 0);
  // Against the truth, averaged over seeds: within 10 % of the plain fit (measured: slightly
  // better, the down-weighting of the noisiest far points helps).
  INFO("mean translation error: robust " << sum_robust / 40 << " mm, svd " << sum_svd / 40);
  CHECK(sum_robust < 1.1 * sum_svd);
}

TEST_CASE("the paper's four small gross errors: robust stays as good as svd") {
  // (1,0,1), (−1,0,1), (0,−1,0), (1,−1,0) mm on touch points 0..3 (section 4.2). Every touch point
  // is off by about the camera noise, so there is nothing to single out; the robust method must
  // not make things worse by throwing away good data.
  const std::vector<int> corners = BoardSpec{}.corner_indices();
  const std::map<int, Eigen::Vector3d> gross = {{corners[0], {1, 0, 1}},
                                                {corners[1], {-1, 0, 1}},
                                                {corners[2], {0, -1, 0}},
                                                {corners[3], {1, -1, 0}}};
  double sum_robust = 0.0, sum_svd = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SyntheticHandEye s = paper_problem(seed, gross);
    for (SolverMethod m : kAllSolverMethods) REQUIRE(run(m, s.problem).success);
    sum_robust +=
        transform_error(run(SolverMethod::robust, s.problem).camera_to_end, s.camera_to_end)
            .translation_mm;
    sum_svd += transform_error(run(SolverMethod::svd, s.problem).camera_to_end, s.camera_to_end)
                   .translation_mm;
  }
  INFO("mean translation error: robust " << sum_robust / 10 << " mm, svd " << sum_svd / 10);
  CHECK(sum_robust < 1.25 * sum_svd);
}

TEST_CASE("danish-svd alone keeps the contaminated solution (the known limitation)") {
  // Documented in docs/solver.md: with 1 bad touch point of 4, the paper's IRLS from the plain
  // SVD does not down-weight it; this is why robust screens per touch point first.
  const std::vector<int> corners = BoardSpec{}.corner_indices();
  const SyntheticHandEye s = paper_problem(3, {{corners[3], Eigen::Vector3d(10, 10, 10)}});
  const HandEyeResult danish = run(SolverMethod::danish_svd, s.problem);
  const HandEyeResult robust = run(SolverMethod::robust, s.problem);
  CHECK(transform_error(danish.camera_to_end, s.camera_to_end).translation_mm >
        2.0 * transform_error(robust.camera_to_end, s.camera_to_end).translation_mm);
}

TEST_CASE("screening statistic: huge for the wrong point, chi-square sized for clean ones") {
  const std::vector<int> corners = BoardSpec{}.corner_indices();
  const SyntheticHandEye s = paper_problem(8, {{corners[1], Eigen::Vector3d(0, 0, 10)}});
  const ScreeningResult r = screen_touch_points(build_correspondences(s.problem), 1e-4, 3);
  REQUIRE(r.flagged == std::vector<int>{1});
  // Mean of χ²(3) statistics over many clean problems is close to 3.
  double sum = 0.0;
  int count = 0;
  for (std::uint64_t seed = 200; seed < 260; ++seed) {
    const ScreeningResult c =
        screen_touch_points(build_correspondences(paper_problem(seed, {}).problem), 1e-4, 3);
    CHECK(c.flagged.empty());
    for (const TouchPointTest& t : c.last) {
      sum += t.statistic;
      ++count;
    }
  }
  INFO("mean clean statistic " << sum / count << " over " << count);
  CHECK(sum / count > 1.5);
  CHECK(sum / count < 6.0);
}
