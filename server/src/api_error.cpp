#include "api_error.hpp"

namespace handeye::server {

std::string status_title(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 409:
      return "Conflict";
    case 413:
      return "Content Too Large";
    case 415:
      return "Unsupported Media Type";
    case 422:
      return "Unprocessable Content";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 504:
      return "Gateway Timeout";
    default:
      return status < 500 ? "Client Error" : "Server Error";
  }
}

nlohmann::json problem_document(const ApiError& error, const std::string& instance,
                                const std::string& request_id) {
  nlohmann::json doc = {{"type", "https://handeye.invalid/problems/" + error.code},
                        {"title", status_title(error.status)},
                        {"status", error.status},
                        {"code", error.code},
                        {"detail", error.what()},
                        {"instance", instance},
                        {"request_id", request_id}};
  if (!error.field.empty()) doc["field"] = error.field;
  if (!error.hint.empty()) doc["hint"] = error.hint;
  for (auto it = error.extra.begin(); it != error.extra.end(); ++it) doc[it.key()] = it.value();
  return doc;
}

}  // namespace handeye::server
