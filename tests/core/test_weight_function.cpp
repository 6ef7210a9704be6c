// Each weight function's shape: values at chosen u against hand-computed numbers, continuity
// where the definition is continuous, monotonicity, and the documented constants.
#include <catch2/catch.hpp>
#include <cmath>

#include "handeye/core/solver_options.hpp"
#include "handeye/core/weight_function.hpp"

using namespace handeye;

TEST_CASE("standard constants are the documented ones") {
  CHECK(WeightFunction::standard(WeightKind::danish).k0 == 2.5);
  CHECK(WeightFunction::standard(WeightKind::huber).k0 == 1.5);
  CHECK(WeightFunction::standard(WeightKind::igg1).k0 == 1.5);
  CHECK(WeightFunction::standard(WeightKind::igg1).k1 == 2.5);
  CHECK(WeightFunction::standard(WeightKind::igg3).k0 == 1.5);
  CHECK(WeightFunction::standard(WeightKind::igg3).k1 == 3.0);
  CHECK(WeightFunction::standard(WeightKind::tukey).k0 == 4.685);
  CHECK(WeightFunction::standard(WeightKind::cauchy).k0 == 2.385);
}

TEST_CASE("weight values at chosen u match hand computation") {
  const auto danish = WeightFunction::standard(WeightKind::danish);
  CHECK(danish(0.0) == 1.0);
  CHECK(danish(2.5) == 1.0);
  CHECK(danish(5.0) == Approx(std::exp(1.0 - 4.0)));  // exp(1 − (5/2.5)²) = e⁻³
  CHECK(danish(-5.0) == Approx(std::exp(-3.0)));
  const auto huber = WeightFunction::standard(WeightKind::huber);
  CHECK(huber(1.0) == 1.0);
  CHECK(huber(3.0) == Approx(0.5));
  const auto igg1 = WeightFunction::standard(WeightKind::igg1);
  CHECK(igg1(1.5) == 1.0);
  CHECK(igg1(2.0) == Approx(0.75));
  CHECK(igg1(2.6) == 0.0);
  const auto igg3 = WeightFunction::standard(WeightKind::igg3);
  CHECK(igg3(2.0) == Approx(0.75 * (1.0 / 1.5) * (1.0 / 1.5)));  // (1.5/2)·((3−2)/(3−1.5))²
  CHECK(igg3(3.0) == 0.0);
  CHECK(igg3(4.0) == 0.0);
  const auto tukey = WeightFunction::standard(WeightKind::tukey);
  CHECK(tukey(4.685 / 2.0) == Approx(0.5625));  // (1 − 1/4)²
  CHECK(tukey(5.0) == 0.0);
  const auto cauchy = WeightFunction::standard(WeightKind::cauchy);
  CHECK(cauchy(2.385) == Approx(0.5));
}

TEST_CASE("weights are non-increasing in u, within [0, 1], continuous where defined so") {
  for (WeightKind kind : {WeightKind::danish, WeightKind::huber, WeightKind::igg1, WeightKind::igg3,
                          WeightKind::tukey, WeightKind::cauchy}) {
    const auto w = WeightFunction::standard(kind);
    INFO(to_string(kind));
    double previous = w(0.0);
    CHECK(previous == 1.0);
    double largest_jump = 0.0;
    for (double u = 0.001; u < 10.0; u += 0.001) {
      const double v = w(u);
      CHECK(v >= 0.0);
      CHECK(v <= 1.0);
      CHECK(v <= previous + 1e-15);
      largest_jump = std::max(largest_jump, previous - v);
      previous = v;
    }
    // IGG-I drops from k0/k1 = 0.6 to 0 at k1 by definition; the others are continuous.
    if (kind == WeightKind::igg1)
      CHECK(largest_jump == Approx(0.6).margin(1e-3));
    else
      CHECK(largest_jump < 0.01);
  }
}

TEST_CASE("the weight from u² is the weight from u") {
  // IRLS takes w from u² = |e|²/σ²: the flat core as u² <= k0², Danish as exp(1 − u²/k0²).
  for (WeightKind kind : {WeightKind::danish, WeightKind::huber, WeightKind::igg1, WeightKind::igg3,
                          WeightKind::tukey, WeightKind::cauchy}) {
    const auto w = WeightFunction::standard(kind);
    INFO(to_string(kind));
    double worst = 0.0;
    for (double u = 0.0; u < 10.0; u += 0.00317) {
      // Away from IGG-I's jump at k1 (u and sqrt(u²) may fall on either side of it).
      if (kind == WeightKind::igg1 && std::abs(u - w.k1) < 1e-9) continue;
      worst = std::max(worst, std::abs(w.of_squared(u * u) - w(u)));
    }
    CHECK(worst < 1e-15);
    CHECK(w.of_squared(w.flat_limit() * w.flat_limit()) == 1.0);  // the core's edge is inside
  }
}

TEST_CASE("names round-trip") {
  for (WeightKind kind : {WeightKind::danish, WeightKind::huber, WeightKind::igg1, WeightKind::igg3,
                          WeightKind::tukey, WeightKind::cauchy})
    CHECK(parse_weight_kind(to_string(kind)) == kind);
  for (SolverMethod m : kAllSolverMethods) CHECK(parse_solver_method(to_string(m)) == m);
  CHECK(to_string(SolverMethod::danish_svd) == "danish-svd");
  CHECK(to_string(SolverMethod::danish_dq) == "danish-dq");
  for (LmLoss l : {LmLoss::none, LmLoss::huber, LmLoss::cauchy, LmLoss::soft_l1})
    CHECK(parse_lm_loss(to_string(l)) == l);
  CHECK_FALSE(parse_solver_method("Danish").has_value());
  CHECK_FALSE(parse_weight_kind("").has_value());
}
