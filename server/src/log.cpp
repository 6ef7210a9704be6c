#include "log.hpp"

#include <spdlog/sinks/stdout_sinks.h>

#include "utc_time.hpp"

namespace handeye::server {
namespace {

LogFormat g_format = LogFormat::text;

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
    nlohmann::json line = {{"time", utc_timestamp()},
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

void log_request(int status, std::string_view method, std::string_view path, double duration_ms,
                 std::string_view request_id, std::string_view client) {
  const auto level = status >= 500 ? spdlog::level::warn : spdlog::level::info;
  if (!spdlog::should_log(level)) return;
  if (g_format == LogFormat::json) {
    // Paths and ids come from the client: escaped by the JSON writer, never pasted raw.
    const nlohmann::json line = {{"time", utc_timestamp()},
                                 {"level", spdlog::level::to_string_view(level).data()},
                                 {"msg", "request"},
                                 {"method", method},
                                 {"path", path},
                                 {"status", status},
                                 {"duration_ms", duration_ms},
                                 {"request_id", request_id},
                                 {"client", client}};
    spdlog::log(level, "{}", line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  spdlog::log(level,
              "request method={} path={} status={} duration_ms={:.3f} request_id={} client={}",
              method, path, status, duration_ms, request_id, client);
}

}  // namespace handeye::server
