#pragma once
// Method + path-pattern routing ("/v1/calibrations/{id}/start") independent of the transport.
// The route table is public so `handeye serve --list-routes` can print it and a test can hold it
// against openapi.yaml.
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace handeye::server {

// Server-sent events: the transport polls `next` and writes what it returns; an empty optional
// ends the stream.
struct EventStream {
  virtual ~EventStream() = default;
  // Appends the text of every event after `cursor` (advancing it) to `out`. Returns false when
  // the stream is over and nothing more will come.
  virtual bool poll(std::size_t& cursor, std::string& out) = 0;
};

struct Request {
  std::string method;
  std::string target;  // as received, with the query
  std::string path;
  std::map<std::string, std::string> query;
  std::map<std::string, std::string> params;  // from the pattern's {name} segments
  std::string body;
  std::string content_type;
  std::string authorization;
  std::string client;  // remote address
  std::string request_id;
  bool mutating = false;  // the matched route changes stored state: token-checked and audited

  // The body as a JSON value; ApiError 400 with the parse position when it is not JSON, 415
  // when the content type says something else.
  nlohmann::json json_body() const;
  const std::string& param(const std::string& name) const;
  std::optional<std::string> query_value(const std::string& name) const;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::shared_ptr<EventStream> events;  // set: a text/event-stream response

  static Response json(const nlohmann::json& value, int status = 200);
  static Response bytes(std::string body, std::string content_type, int status = 200);
};

using Handler = std::function<Response(Request&)>;

struct Route {
  std::string method;   // GET, POST, PUT, DELETE
  std::string pattern;  // "/v1/jobs/{id}"
  Handler handler;
  bool blocking = false;  // does device I/O: runs on a worker thread, never on the event loop
  bool mutating = false;  // requires the bearer token when one is configured
  std::vector<std::string> segments;  // the pattern split at '/', once, not per request
};

class Router {
 public:
  void add(std::string method, std::string pattern, Handler handler, bool blocking = false);
  // A POST that computes an answer from its body and stores nothing (POST /v1/solve): open
  // without the token and not audited, so a solve costs no disk write.
  void add_computation(std::string method, std::string pattern, Handler handler);

  struct Match {
    const Route* route = nullptr;
    std::map<std::string, std::string> params;
    std::vector<std::string> allowed;  // methods of the path when the method did not match
  };
  Match match(const std::string& method, const std::string& path) const;

  const std::vector<Route>& routes() const { return routes_; }

 private:
  std::vector<Route> routes_;
};

// Splits "/a/b?x=1&y=2" into path and decoded query parameters.
void parse_target(const std::string& target, std::string& path,
                  std::map<std::string, std::string>& query);

}  // namespace handeye::server
