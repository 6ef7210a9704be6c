#include "router.hpp"

#include "api_error.hpp"

namespace handeye::server {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    parts.push_back(path.substr(start, end - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return parts;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string url_decode(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '+') {
      out += ' ';
    } else if (text[i] == '%' && i + 2 < text.size() && hex_value(text[i + 1]) >= 0 &&
               hex_value(text[i + 2]) >= 0) {
      out += static_cast<char>(hex_value(text[i + 1]) * 16 + hex_value(text[i + 2]));
      i += 2;
    } else {
      out += text[i];
    }
  }
  return out;
}

}  // namespace

nlohmann::json Request::json_body() const {
  // curl -d sends application/x-www-form-urlencoded unless told otherwise: read it as JSON too.
  if (!content_type.empty() && content_type.find("json") == std::string::npos &&
      content_type.find("x-www-form-urlencoded") == std::string::npos)
    throw ApiError(415, "unsupported_media_type",
                   "the body must be JSON, got Content-Type '" + content_type + "'", "Content-Type",
                   "send Content-Type: application/json");
  if (body.empty())
    throw ApiError(400, "missing_body", "the request needs a JSON body", "(body)",
                   "send a JSON object, see openapi.yaml");
  try {
    return nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    throw ApiError(400, "invalid_json",
                   "the body is not valid JSON (at byte " + std::to_string(e.byte) + ")", "(body)",
                   "check the JSON syntax; NaN and Infinity are not JSON");
  }
}

const std::string& Request::param(const std::string& name) const {
  static const std::string empty;
  auto it = params.find(name);
  return it == params.end() ? empty : it->second;
}

std::optional<std::string> Request::query_value(const std::string& name) const {
  auto it = query.find(name);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

Response Response::json(const nlohmann::json& value, int status) {
  Response r;
  r.status = status;
  r.body = value.dump();
  return r;
}

Response Response::bytes(std::string body, std::string content_type, int status) {
  Response r;
  r.status = status;
  r.body = std::move(body);
  r.content_type = std::move(content_type);
  return r;
}

void Router::add(std::string method, std::string pattern, Handler handler, bool blocking) {
  Route route;
  route.mutating = method != "GET" && method != "HEAD";
  route.method = std::move(method);
  route.pattern = std::move(pattern);
  route.handler = std::move(handler);
  route.blocking = blocking;
  route.segments = split_path(route.pattern);
  routes_.push_back(std::move(route));
}

void Router::add_computation(std::string method, std::string pattern, Handler handler) {
  add(std::move(method), std::move(pattern), std::move(handler));
  routes_.back().mutating = false;
}

Router::Match Router::match(const std::string& method, const std::string& path) const {
  Match result;
  const std::vector<std::string> parts = split_path(path);
  for (const Route& route : routes_) {
    const std::vector<std::string>& pattern = route.segments;
    if (pattern.size() != parts.size()) continue;
    std::map<std::string, std::string> params;
    bool ok = true;
    for (std::size_t i = 0; i < parts.size() && ok; ++i) {
      const std::string& p = pattern[i];
      if (p.size() > 2 && p.front() == '{' && p.back() == '}') {
        if (parts[i].empty())
          ok = false;
        else
          params[p.substr(1, p.size() - 2)] = url_decode(parts[i]);
      } else if (p != parts[i]) {
        ok = false;
      }
    }
    if (!ok) continue;
    if (route.method == method || (method == "HEAD" && route.method == "GET")) {
      result.route = &route;
      result.params = std::move(params);
      return result;
    }
    result.allowed.push_back(route.method);
  }
  return result;
}

void parse_target(const std::string& target, std::string& path,
                  std::map<std::string, std::string>& query) {
  const std::size_t q = target.find('?');
  path = target.substr(0, q);
  if (path.empty()) path = "/";
  if (q == std::string::npos) return;
  std::size_t start = q + 1;
  while (start < target.size()) {
    std::size_t amp = target.find('&', start);
    if (amp == std::string::npos) amp = target.size();
    const std::string pair = target.substr(start, amp - start);
    const std::size_t eq = pair.find('=');
    if (!pair.empty()) {
      if (eq == std::string::npos)
        query[url_decode(pair)] = "";
      else
        query[url_decode(pair.substr(0, eq))] = url_decode(pair.substr(eq + 1));
    }
    start = amp + 1;
  }
}

}  // namespace handeye::server
