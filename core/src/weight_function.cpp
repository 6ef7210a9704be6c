#include "handeye/core/weight_function.hpp"

#include <cmath>

namespace handeye {

std::string_view to_string(WeightKind kind) {
  switch (kind) {
    case WeightKind::danish:
      return "danish";
    case WeightKind::huber:
      return "huber";
    case WeightKind::igg1:
      return "igg1";
    case WeightKind::igg3:
      return "igg3";
    case WeightKind::tukey:
      return "tukey";
    case WeightKind::cauchy:
      return "cauchy";
  }
  return "?";
}

std::optional<WeightKind> parse_weight_kind(std::string_view text) {
  for (WeightKind kind : {WeightKind::danish, WeightKind::huber, WeightKind::igg1, WeightKind::igg3,
                          WeightKind::tukey, WeightKind::cauchy})
    if (to_string(kind) == text) return kind;
  return std::nullopt;
}

WeightFunction WeightFunction::standard(WeightKind kind) {
  switch (kind) {
    case WeightKind::danish:
      return {kind, 2.5, 0.0};
    case WeightKind::huber:
      return {kind, 1.5, 0.0};
    case WeightKind::igg1:
      return {kind, 1.5, 2.5};
    case WeightKind::igg3:
      return {kind, 1.5, 3.0};
    case WeightKind::tukey:
      return {kind, 4.685, 0.0};
    case WeightKind::cauchy:
      return {kind, 2.385, 0.0};
  }
  return {};
}

double WeightFunction::tail(double u) const {
  u = std::abs(u);
  switch (kind) {
    case WeightKind::danish:  // formula (19)
      return u <= k0 ? 1.0 : std::exp(1.0 - (u / k0) * (u / k0));
    case WeightKind::huber:
      return u <= k0 ? 1.0 : k0 / u;
    case WeightKind::igg1:
      if (u <= k0) return 1.0;
      return u <= k1 ? k0 / u : 0.0;
    case WeightKind::igg3: {
      if (u <= k0) return 1.0;
      if (u > k1) return 0.0;
      const double taper = (k1 - u) / (k1 - k0);
      return (k0 / u) * taper * taper;
    }
    case WeightKind::tukey: {
      if (u > k0) return 0.0;
      const double a = 1.0 - (u / k0) * (u / k0);
      return a * a;
    }
    case WeightKind::cauchy:
      return 1.0 / (1.0 + (u / k0) * (u / k0));
  }
  return 1.0;
}

}  // namespace handeye
