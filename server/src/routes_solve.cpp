// Solving: the stateless POST /v1/solve, per-calibration solve with stored results, activation
// and the problem export. Everything in the one document format (api/).
#include "body_fields.hpp"
#include "calibration.hpp"
#include "daemon.hpp"
#include "handeye/api/problem_document.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/api/solver_options_document.hpp"
#include "handeye/api/tcp_document.hpp"
#include "handeye/core/hand_eye_solver.hpp"
#include "handeye/core/tcp_calibration.hpp"

namespace handeye::server {
namespace {

ApiError document_error(const std::vector<api::DocumentError>& errors, const std::string& hint) {
  const api::DocumentError& first = errors.front();
  ApiError error(422, "invalid_problem", first.message,
                 first.field.empty() ? "(body)" : first.field, hint);
  Json all = Json::array();
  for (const api::DocumentError& e : errors)
    all.push_back({{"field", e.field}, {"message", e.message}});
  error.extra["errors"] = all;
  return error;
}

ApiError solve_failure(const HandEyeResult& result, const std::string& hint) {
  std::string field = "(problem)", message = "the solve failed";
  std::string code = "solve_failed";
  for (const Diagnostic& d : result.diagnostics)
    if (d.severity == Severity::error) {
      field = d.field.empty() ? field : d.field;
      message = d.message;
      code = d.code;
      break;
    }
  ApiError error(422, code, message, field, hint);
  error.extra["result"] = from_document(api::result_document_to_json(result));
  return error;
}

Response document_response(const api::Json& document, int status = 200) {
  Response r;
  r.status = status;
  r.body = document.dump();
  return r;
}

}  // namespace

void add_solve_routes(Daemon& d) {
  // Stateless: the body is a problem document, the answer its result document.
  d.router.add_computation("POST", "/v1/solve", [](Request& request) {
    if (!request.content_type.empty() && request.content_type.find("json") == std::string::npos &&
        request.content_type.find("x-www-form-urlencoded") == std::string::npos)
      throw ApiError(415, "unsupported_media_type", "the body must be a JSON problem document",
                     "Content-Type", "send Content-Type: application/json");
    // Read from the text without a JSON tree when it can be (the same checks either way).
    // Syntax (and repeated keys) is a malformed request, 400; bad fields are 422.
    api::ProblemText text = api::read_problem_document_text(request.body);
    api::Parsed<api::ProblemDocument>& parsed = text.document;
    if (text.malformed) {
      ApiError error =
          document_error(parsed.errors, "send a JSON problem document; NaN is not JSON");
      error.status = 400;
      error.code = "invalid_json";
      throw error;
    }
    if (!parsed.ok())
      throw document_error(parsed.errors, "fix the problem document (docs/documents.md)");
    const HandEyeResult result = solve(parsed.value->options, parsed.value->problem);
    if (!result.success) throw solve_failure(result, "see the diagnostics of the result");
    Response r;
    r.body = api::result_document_text(result);  // no tree: the hot path of the daemon
    return r;
  });

  d.router.add("GET", "/v1/calibrations/{id}/problem", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    return document_response(assemble_problem(*d.store, calibration));
  });

  d.router.add("POST", "/v1/calibrations/{id}/solve", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    Json body = request.body.empty() ? Json::object() : request.json_body();
    require_object(body, {"method", "solver"});
    Json solver = calibration["solver"];
    if (body.contains("solver")) {
      if (!body["solver"].is_object())
        throw ApiError(400, "invalid_type", "expected an object, got " + describe(body["solver"]),
                       "solver", "send solver options as in the problem document");
      for (auto it = body["solver"].begin(); it != body["solver"].end(); ++it)
        solver[it.key()] = it.value();
    }
    if (auto method = optional_string(body, "method")) {
      if (!parse_solver_method(*method))
        throw ApiError(422, "unknown_method", "unknown solver method '" + *method + "'", "method",
                       "use one of: " + api::solver_method_names());
      solver["method"] = *method;
    }
    const std::string id = calibration["id"];
    const api::Json problem = assemble_problem(*d.store, calibration, solver);
    if (problem["captures"].empty())
      throw ApiError(422, "not_enough_data", "the calibration has no captures yet", "captures",
                     "POST /v1/calibrations/" + id + "/start or .../captures first");
    if (problem["touch_points"].size() < 3)
      throw ApiError(422, "not_enough_data",
                     "the calibration has " + std::to_string(problem["touch_points"].size()) +
                         " touch points; at least 3 are needed (the paper uses the 4 corners)",
                     "touch_points",
                     "POST /v1/calibrations/" + id + "/touch-points for each corner");
    api::Parsed<api::ProblemDocument> parsed = api::parse_problem_document(problem);
    if (!parsed.ok())
      throw document_error(parsed.errors,
                           "the stored data does not form a valid problem; "
                           "GET /v1/calibrations/" +
                               id + "/problem shows it");
    const HandEyeResult result = solve(parsed.value->options, parsed.value->problem);
    if (!result.success) throw solve_failure(result, "add captures or fix the touch points");
    const api::Json document = api::result_document_to_json(result);
    const std::string result_id = new_id("res_");
    d.store->insert_result(id, result_id, std::string(to_string(result.method)),
                           from_document(document));
    Response r = document_response(document, 201);
    r.headers.emplace_back("Location", "/v1/calibrations/" + id + "/results/" + result_id);
    r.headers.emplace_back("X-Result-Id", result_id);
    return r;
  });

  d.router.add("GET", "/v1/calibrations/{id}/results", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    return Response::json({{"results", d.store->results(calibration["id"])}});
  });

  d.router.add("GET", "/v1/calibrations/{id}/results/{result_id}", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    std::optional<Json> result = d.store->result(calibration["id"], request.param("result_id"));
    if (!result)
      throw ApiError(404, "result_not_found", "no result '" + request.param("result_id") + "'",
                     "result_id",
                     "GET /v1/calibrations/" + request.param("id") + "/results lists them");
    return Response::json(*result);
  });

  d.router.add("POST", "/v1/calibrations/{id}/activate", [&d](Request& request) {
    const Json calibration = require_calibration(*d.store, request.param("id"));
    const std::string id = calibration["id"];
    Json body = request.body.empty() ? Json::object() : request.json_body();
    require_object(body, {"result_id"});
    std::string result_id;
    if (auto given = optional_string(body, "result_id")) {
      if (!d.store->result(id, *given))
        throw ApiError(404, "result_not_found", "no result '" + *given + "' in " + id, "result_id",
                       "GET /v1/calibrations/" + id + "/results lists them");
      result_id = *given;
    } else {
      const std::vector<Json> results = d.store->results(id);
      for (const Json& r : results)
        if (r.value("success", false)) result_id = r["id"];
      if (result_id.empty())
        throw ApiError(422, "no_result", "the calibration has no result to activate", "result_id",
                       "POST /v1/calibrations/" + id + "/solve first");
    }
    d.store->set_active(id, result_id);
    return Response::json(*d.store->active());
  });

  d.router.add("GET", "/v1/active", [&d](Request&) {
    std::optional<Json> active = d.store->active();
    if (!active)
      throw ApiError(404, "no_active_calibration", "no calibration is active", "",
                     "POST /v1/calibrations/{id}/activate");
    (*active)["result"] =
        d.store->result((*active)["calibration_id"], (*active)["result_id"]).value_or(Json());
    return Response::json(*active);
  });

  // TCP four-point calibration: a TCP document in, its result document out (stateless).
  d.router.add_computation("POST", "/v1/tcp", [](Request& request) {
    if (!request.content_type.empty() && request.content_type.find("json") == std::string::npos &&
        request.content_type.find("x-www-form-urlencoded") == std::string::npos)
      throw ApiError(415, "unsupported_media_type", "the body must be a JSON TCP document",
                     "Content-Type", "send Content-Type: application/json");
    api::Parsed<api::TcpDocument> parsed = api::parse_tcp_document_text(request.body);
    if (!parsed.ok())
      throw document_error(parsed.errors, "fix the TCP document (docs/documents.md)");
    const TcpResult result = solve_tcp(parsed.value->options, parsed.value->problem);
    if (!result.success) {
      std::string field = "(problem)", message = "the TCP solve failed", code = "solve_failed";
      for (const Diagnostic& diag : result.diagnostics)
        if (diag.severity == Severity::error) {
          field = diag.field.empty() ? field : diag.field;
          message = diag.message;
          code = diag.code;
          break;
        }
      ApiError error(422, code, message, field,
                     "touch one fixed point from 4+ varied orientations");
      error.extra["result"] = from_document(api::tcp_result_document_to_json(result));
      throw error;
    }
    return document_response(api::tcp_result_document_to_json(result));
  });
}

}  // namespace handeye::server
