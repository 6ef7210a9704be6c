#pragma once
// Daemon logging through spdlog: human text by default ("message key=value ..."), or one JSON
// object per line (log.format = "json") for log collectors. Everything goes to stderr.
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>
#include <string>

#include "config.hpp"

namespace handeye::server {

void setup_logging(LogFormat format, const std::string& level);

// One log line: a message plus structured fields.
void log_event(spdlog::level::level_enum level, const std::string& message,
               const nlohmann::json& fields = nlohmann::json::object());

}  // namespace handeye::server
