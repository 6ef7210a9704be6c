#pragma once
// An error the API reports as application/problem+json (RFC 9457): the HTTP status, a stable
// code, what went wrong, the offending field (a JSON path into the request, or a parameter name)
// and a hint saying how to fix it. Handlers throw it; the router turns it into the response.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace handeye::server {

struct ApiError : std::runtime_error {
  ApiError(int status, std::string code, std::string detail, std::string field = {},
           std::string hint = {})
      : std::runtime_error(detail),
        status(status),
        code(std::move(code)),
        field(std::move(field)),
        hint(std::move(hint)) {}
  int status;
  std::string code;  // e.g. "invalid_json", "not_found", "device_busy"
  std::string field;
  std::string hint;
  nlohmann::json extra = nlohmann::json::object();  // merged into the problem document
};

// The problem document of an error.
nlohmann::json problem_document(const ApiError& error, const std::string& instance,
                                const std::string& request_id);

// Standard reason phrase for a status ("Not Found").
std::string status_title(int status);

}  // namespace handeye::server
