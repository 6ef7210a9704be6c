#include "handeye/core/solver_options.hpp"

namespace handeye {

std::string_view to_string(SolverMethod method) {
  switch (method) {
    case SolverMethod::svd:
      return "svd";
    case SolverMethod::danish_svd:
      return "danish-svd";
    case SolverMethod::huber_svd:
      return "huber-svd";
    case SolverMethod::igg1_svd:
      return "igg1-svd";
    case SolverMethod::igg3_svd:
      return "igg3-svd";
    case SolverMethod::lm:
      return "lm";
    case SolverMethod::danish_dq:
      return "danish-dq";
    case SolverMethod::robust:
      return "robust";
  }
  return "?";
}

std::optional<SolverMethod> parse_solver_method(std::string_view text) {
  for (SolverMethod method : kAllSolverMethods)
    if (to_string(method) == text) return method;
  return std::nullopt;
}

std::string_view to_string(LmLoss loss) {
  switch (loss) {
    case LmLoss::none:
      return "none";
    case LmLoss::huber:
      return "huber";
    case LmLoss::cauchy:
      return "cauchy";
    case LmLoss::soft_l1:
      return "soft-l1";
  }
  return "?";
}

std::optional<LmLoss> parse_lm_loss(std::string_view text) {
  for (LmLoss loss : {LmLoss::none, LmLoss::huber, LmLoss::cauchy, LmLoss::soft_l1})
    if (to_string(loss) == text) return loss;
  return std::nullopt;
}

}  // namespace handeye
