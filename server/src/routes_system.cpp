// Health, readiness, version, the route table and the audit trail.
#include "body_fields.hpp"
#include "daemon.hpp"

namespace handeye::server {

void add_system_routes(Daemon& d) {
  d.router.add("GET", "/v1/health", [](Request&) { return Response::json({{"status", "ok"}}); });
  d.router.add("GET", "/v1/ready", [&d](Request&) {
    if (!d.ready) {
      ApiError e(503, "not_ready", "the daemon is starting or shutting down", "", "retry shortly");
      throw e;
    }
    return Response::json({{"status", "ready"},
                           {"store", {{"schema_version", d.store->schema_version()}}},
                           {"devices", d.devices->holder().is_null() ? "idle" : "busy"}});
  });
  d.router.add("GET", "/v1/version", [&d](Request&) {
    return Response::json({{"name", "handeye"},
                           {"version", HANDEYE_VERSION},
                           {"api", "v1"},
                           {"schema_version", Store::kSchemaVersion},
                           {"started_at", d.started_at},
                           {"simulated", d.simulated()}});
  });
  d.router.add("GET", "/v1/routes", [&d](Request&) {
    Json routes = Json::array();
    for (const Route& r : d.router.routes())
      routes.push_back({{"method", r.method},
                        {"path", r.pattern},
                        {"mutating", r.mutating},
                        {"device", r.blocking}});
    return Response::json({{"routes", routes}});
  });
  d.router.add("GET", "/v1/audit", [&d](Request& request) {
    int limit = 100;
    if (auto v = request.query_value("limit")) {
      try {
        limit = std::stoi(*v);
      } catch (const std::exception&) {
        limit = -1;
      }
      if (limit < 1 || limit > 10000)
        throw ApiError(400, "invalid_parameter", "limit must be an integer in [1, 10000]", "limit",
                       "e.g. ?limit=50");
    }
    return Response::json({{"entries", d.store->audit_trail(limit)}});
  });
}

}  // namespace handeye::server
