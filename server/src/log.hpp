#pragma once
// Daemon logging through spdlog: human text by default ("message key=value ..."), or one JSON
// object per line (log.format = "json") for log collectors. Everything goes to stderr.
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "config.hpp"

namespace handeye::server {

void setup_logging(LogFormat format, const std::string& level);

// One log line: a message plus structured fields.
void log_event(spdlog::level::level_enum level, const std::string& message,
               const nlohmann::json& fields = nlohmann::json::object());

// The one line of every HTTP request ("request method=... path=... status=... duration_ms=...
// request_id=... client=..."), formatted straight into the line: no JSON value is built, and
// nothing at all when the level is off.
void log_request(int status, std::string_view method, std::string_view path, double duration_ms,
                 std::string_view request_id, std::string_view client);

}  // namespace handeye::server
