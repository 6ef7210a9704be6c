#pragma once
// Weight functions of iteratively re-weighted least squares, w(u) with u = |e|/σ the
// standardized residual (section 3.4). Constants (docs/solver.md):
//   danish  formula (19): w = 1 for u <= k0, exp(1 - (u/k0)²) beyond; k0 = 2.5 (the paper)
//   huber   w = 1 for u <= k0, k0/u beyond; k0 = 1.5 (geodetic practice)
//   igg1    IGG-I (Zhou 1989): 1 for u <= k0, k0/u for k0 < u <= k1, 0 beyond; k0 = 1.5, k1 = 2.5
//   igg3    IGG-III (Yang 2002): 1 for u <= k0, (k0/u)·((k1-u)/(k1-k0))² for k0 < u <= k1, 0
//           beyond; k0 = 1.5, k1 = 3.0
//   tukey   biweight (1 - (u/k0)²)² for u <= k0, 0 beyond; k0 = 4.685
//   cauchy  1 / (1 + (u/k0)²); k0 = 2.385
#include <cmath>
#include <optional>
#include <string_view>

namespace handeye {

enum class WeightKind { danish, huber, igg1, igg3, tukey, cauchy };

std::string_view to_string(WeightKind kind);
std::optional<WeightKind> parse_weight_kind(std::string_view text);

struct WeightFunction {
  WeightKind kind = WeightKind::danish;
  double k0 = 2.5;
  double k1 = 0.0;  // used by igg1 and igg3 only

  // The documented default constants of `kind`.
  static WeightFunction standard(WeightKind kind);

  // The flat core: w = 1 for |u| <= flat_limit(); k0 for danish, huber, igg1 and igg3, 0 for
  // tukey and cauchy (w = 1 at u = 0 only). IRLS tests |e|² against (flat_limit·σ)² and needs
  // neither the square root nor the call for the points inside, most of them.
  double flat_limit() const {
    return kind != WeightKind::tukey && kind != WeightKind::cauchy ? k0 : 0.0;
  }

  // w(u) in [0, 1], for u >= 0 (the sign of u is ignored). Inline for the flat part.
  double operator()(double u) const {
    const double flat = flat_limit();
    return u <= flat && u >= -flat ? 1.0 : tail(u);
  }

  // w(u) from u² (>= 0): the flat core and the Danish tail exp(1 − u²/k0²) need no square root.
  double of_squared(double u_sq) const {
    const double flat = flat_limit();
    if (u_sq <= flat * flat) return 1.0;
    return kind == WeightKind::danish ? std::exp(1.0 - u_sq / (k0 * k0)) : tail(std::sqrt(u_sq));
  }

 private:
  double tail(double u) const;  // every case; the flat part too
};

}  // namespace handeye
