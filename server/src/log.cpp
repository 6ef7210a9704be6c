#include "log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <chrono>
#include <ctime>

namespace handeye::server {
namespace {

LogFormat g_format = LogFormat::text;

std::string utc_now_iso() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buffer, static_cast<int>(ms));
  return out;
}

}  // namespace

void setup_logging(LogFormat format, const std::string& level) {
  g_format = format;
  auto logger = spdlog::stderr_logger_mt("handeye");
  spdlog::set_default_logger(logger);
  // JSON lines carry their own timestamp and level; text lines get spdlog's.
  spdlog::set_pattern(format == LogFormat::json ? "%v" : "%Y-%m-%dT%H:%M:%S.%e %l %v");
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::flush_on(spdlog::level::info);
}

void log_event(spdlog::level::level_enum level, const std::string& message,
               const nlohmann::json& fields) {
  if (!spdlog::should_log(level)) return;
  if (g_format == LogFormat::json) {
    nlohmann::json line = {{"time", utc_now_iso()},
                           {"level", spdlog::level::to_string_view(level).data()},
                           {"msg", message}};
    for (auto it = fields.begin(); it != fields.end(); ++it) line[it.key()] = it.value();
    spdlog::log(level, "{}", line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  std::string text = message;
  for (auto it = fields.begin(); it != fields.end(); ++it) {
    text += ' ';
    text += it.key();
    text += '=';
    text += it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
  }
  spdlog::log(level, "{}", text);
}

}  // namespace handeye::server
