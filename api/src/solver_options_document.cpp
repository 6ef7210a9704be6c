#include "handeye/api/solver_options_document.hpp"

#include "document_reader.hpp"
#include "solver_options_reader.hpp"

namespace handeye::api {

using detail::DocumentReader;
using detail::Json;
using detail::member_path;

namespace {

constexpr WeightKind kAllWeightKinds[] = {WeightKind::danish, WeightKind::huber,
                                          WeightKind::igg1,   WeightKind::igg3,
                                          WeightKind::tukey,  WeightKind::cauchy};
constexpr LmLoss kAllLmLosses[] = {LmLoss::none, LmLoss::huber, LmLoss::cauchy, LmLoss::soft_l1};

template <class Range>
std::string names_of(const Range& values) {
  std::string text;
  for (const auto& v : values) {
    if (!text.empty()) text += ", ";
    text.append("\"").append(to_string(v)).append("\"");  // GCC 12 -Wrestrict false positive
  }
  return text;
}

bool uses_k1(WeightKind kind) {
  return kind == WeightKind::igg1 || kind == WeightKind::igg3;
}

template <detail::JsonValue V>
std::optional<WeightFunction> read_weight(DocumentReader& reader, const V& value,
                                          const std::string& path) {
  const std::size_t before = reader.errors().size();
  if (!reader.object(value, path, {"function", "k0", "k1"})) return std::nullopt;
  WeightFunction weight;
  const auto function = reader.required(value, path, "function");
  if (!function) return std::nullopt;
  const std::string function_path = member_path(path, "function");
  const std::optional<std::string> name = reader.string(*function, function_path);
  if (!name) return std::nullopt;
  const std::optional<WeightKind> kind = parse_weight_kind(*name);
  if (!kind) {
    reader.error(function_path,
                 "unknown weight function \"" + *name + "\"; one of " + names_of(kAllWeightKinds));
    return std::nullopt;
  }
  weight = WeightFunction::standard(*kind);
  if (auto k0 = DocumentReader::optional(value, "k0")) {
    if (std::optional<double> x = reader.number(*k0, member_path(path, "k0"))) {
      if (*x <= 0.0)
        reader.error(member_path(path, "k0"), "must be greater than 0");
      else
        weight.k0 = *x;
    }
  }
  if (auto k1 = DocumentReader::optional(value, "k1")) {
    const std::string k1_path = member_path(path, "k1");
    if (!uses_k1(*kind)) {
      reader.error(k1_path, "only the \"igg1\" and \"igg3\" weight functions use k1");
    } else if (std::optional<double> x = reader.number(*k1, k1_path)) {
      weight.k1 = *x;
    }
  }
  if (uses_k1(*kind) && reader.errors().size() == before && weight.k1 <= weight.k0)
    reader.error(member_path(path, "k1"),
                 "must be greater than k0 (" + std::to_string(weight.k0) + ")");
  if (reader.errors().size() != before) return std::nullopt;
  return weight;
}

}  // namespace

std::string solver_method_names() {
  return names_of(kAllSolverMethods);
}

Json solver_options_to_json(const SolverOptions& options) {
  Json weight = nullptr;
  if (options.weight) {
    weight = Json{{"function", std::string(to_string(options.weight->kind))},
                  {"k0", options.weight->k0}};
    if (uses_k1(options.weight->kind)) weight["k1"] = options.weight->k1;
  }
  return Json{{"method", std::string(to_string(options.method))},
              {"max_iterations", options.max_iterations},
              {"tolerance", options.tolerance},
              {"weight", std::move(weight)},
              {"screening_alpha", options.screening_alpha},
              {"min_inlier_touch_points", options.min_inlier_touch_points},
              {"lm_loss", std::string(to_string(options.lm_loss))},
              {"lm_loss_scale", options.lm_loss_scale},
              {"joint_refinement", options.joint_refinement},
              {"check_conventions", options.check_conventions}};
}

Parsed<SolverOptions> parse_solver_options(const Json& value, const std::string& path) {
  return detail::read_solver_options(value, path);
}

namespace detail {

template <class V>
Parsed<SolverOptions> read_solver_options(const V& value, const std::string& path) {
  Parsed<SolverOptions> out;
  DocumentReader reader;
  SolverOptions options;
  if (reader.object(value, path,
                    {"method", "max_iterations", "tolerance", "weight", "screening_alpha",
                     "min_inlier_touch_points", "lm_loss", "lm_loss_scale", "joint_refinement",
                     "check_conventions"})) {
    auto field = [&](std::string_view key) { return member_path(path, key); };
    if (auto v = DocumentReader::optional(value, "method")) {
      if (std::optional<std::string> name = reader.string(*v, field("method"))) {
        if (std::optional<SolverMethod> m = parse_solver_method(*name))
          options.method = *m;
        else
          reader.error(field("method"),
                       "unknown method \"" + *name + "\"; one of " + solver_method_names());
      }
    }
    if (auto v = DocumentReader::optional(value, "max_iterations")) {
      if (std::optional<int> n = reader.integer(*v, field("max_iterations"))) {
        if (*n < 1 || *n > 100000)
          reader.error(field("max_iterations"), "must be between 1 and 100000");
        else
          options.max_iterations = *n;
      }
    }
    if (auto v = DocumentReader::optional(value, "tolerance")) {
      if (std::optional<double> x = reader.number(*v, field("tolerance"))) {
        if (*x < 0.0)
          reader.error(field("tolerance"), "must not be negative");
        else
          options.tolerance = *x;
      }
    }
    if (auto v = DocumentReader::optional(value, "weight")) {
      if (!v->is_null()) options.weight = read_weight(reader, *v, field("weight"));
    }
    if (auto v = DocumentReader::optional(value, "screening_alpha")) {
      if (std::optional<double> x = reader.number(*v, field("screening_alpha"))) {
        if (*x <= 0.0 || *x >= 1.0)
          reader.error(field("screening_alpha"), "must be a probability in (0, 1)");
        else
          options.screening_alpha = *x;
      }
    }
    if (auto v = DocumentReader::optional(value, "min_inlier_touch_points")) {
      if (std::optional<int> n = reader.integer(*v, field("min_inlier_touch_points"))) {
        if (*n < 1)
          reader.error(field("min_inlier_touch_points"), "must be at least 1");
        else
          options.min_inlier_touch_points = *n;
      }
    }
    if (auto v = DocumentReader::optional(value, "lm_loss")) {
      if (std::optional<std::string> name = reader.string(*v, field("lm_loss"))) {
        if (std::optional<LmLoss> loss = parse_lm_loss(*name))
          options.lm_loss = *loss;
        else
          reader.error(field("lm_loss"),
                       "unknown loss \"" + *name + "\"; one of " + names_of(kAllLmLosses));
      }
    }
    if (auto v = DocumentReader::optional(value, "lm_loss_scale")) {
      if (std::optional<double> x = reader.number(*v, field("lm_loss_scale"))) {
        if (*x < 0.0)
          reader.error(field("lm_loss_scale"), "must not be negative (0 = automatic)");
        else
          options.lm_loss_scale = *x;
      }
    }
    if (auto v = DocumentReader::optional(value, "joint_refinement")) {
      if (std::optional<bool> b = reader.boolean(*v, field("joint_refinement")))
        options.joint_refinement = *b;
    }
    if (auto v = DocumentReader::optional(value, "check_conventions")) {
      if (std::optional<bool> b = reader.boolean(*v, field("check_conventions")))
        options.check_conventions = *b;
    }
  }
  out.errors = reader.take_errors();
  if (out.errors.empty()) out.value = options;
  return out;
}

template Parsed<SolverOptions> read_solver_options(const Json&, const std::string&);
template Parsed<SolverOptions> read_solver_options(const TapeValue&, const std::string&);

}  // namespace detail

}  // namespace handeye::api
