// The paper's protocol (4 touch points, m = 8 captures) with its gross errors: the default method
// must find a wrong touch point and only it, and stay quiet on clean data.
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>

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

namespace {

// Section 3.4 written out plainly: full weighted fit by a Jacobi SVD each iteration, residual
// norms, σ = sqrt(Σ e² / n), u = |e| / σ, Danish weights (19), stop on the transform change.
struct PlainIrls {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  std::vector<double> w;
  int fits = 0;
};

PlainIrls plain_danish_irls(const Correspondences& c, int max_iterations, double tolerance) {
  const std::size_t n = c.size();
  PlainIrls r;
  r.w.assign(n, 1.0);
  auto fit = [&] {
    double sw = 0.0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero(), me = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      sw += r.w[i];
      mc += r.w[i] * c.camera[i];
      me += r.w[i] * c.end[i];
    }
    mc /= sw;
    me /= sw;
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i)
      h += r.w[i] * (c.camera[i] - mc) * (c.end[i] - me).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d d(1.0, 1.0, 1.0);
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) d.z() = -1.0;
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = svd.matrixV() * d.asDiagonal() * svd.matrixU().transpose();
    x.translation() = me - x.linear() * mc;
    return x;
  };
  auto reweight = [&] {
    std::vector<double> e(n);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      e[i] = (c.end[i] - r.x * c.camera[i]).norm();
      sum += e[i] * e[i];
    }
    const double sigma = std::sqrt(sum / static_cast<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      const double u = e[i] / sigma;
      r.w[i] = u <= 2.5 ? 1.0 : std::exp(1.0 - (u / 2.5) * (u / 2.5));
    }
  };
  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  for (int it = 1; it <= max_iterations; ++it) {
    r.x = fit();
    r.fits = it;
    const double change = (r.x.translation() - previous.translation()).norm() +
                          Eigen::AngleAxisd(previous.linear().transpose() * r.x.linear()).angle();
    if (it > 1 && change < tolerance) break;
    previous = r.x;
    reweight();
  }
  reweight();
  return r;
}

}  // namespace

TEST_CASE("danish-svd (moved-weight sums, warm-started rotation) matches a plain IRLS") {
  int down_weighted = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SyntheticHandEyeSpec spec;
    spec.seed = seed;
    spec.captures = 6 + static_cast<int>(seed % 6);
    if (seed % 3 == 0) spec.gross_errors_mm[spec.board.corner_indices()[seed % 4]] = {4, -3, 6};
    const SyntheticHandEye s = make_synthetic_hand_eye(spec);
    const Correspondences c = build_correspondences(s.problem);
    SolverOptions options;
    options.method = SolverMethod::danish_svd;
    options.check_conventions = false;
    const HandEyeResult r = solve(options, s.problem);
    REQUIRE(r.success);
    const PlainIrls plain = plain_danish_irls(c, options.max_iterations, options.tolerance);
    // The iteration stops within the 1e-9 tolerance of its fixed point: both runs agree to well
    // inside it, and take the same number of fits.
    CHECK(r.iterations == plain.fits);
    CHECK((r.camera_to_end.translation() - plain.x.translation()).norm() < 1e-9);
    CHECK((r.camera_to_end.linear() - plain.x.linear()).norm() < 1e-11);
    REQUIRE(r.points.size() == c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
      CHECK(r.points[i].weight == Approx(plain.w[i]).margin(1e-9));
      if (plain.w[i] < 1.0) ++down_weighted;
    }
  }
  CHECK(down_weighted > 0);  // the re-weighting was exercised
}
