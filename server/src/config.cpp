#include "config.hpp"

#include <cstdlib>
#include <set>

#include "json_file.hpp"
#include "range_calibration_document.hpp"

namespace handeye::server {
namespace {

using nlohmann::json;

void reject_unknown(const json& object, const std::string& path,
                    const std::set<std::string>& known) {
  for (auto it = object.begin(); it != object.end(); ++it)
    if (!known.count(it.key()))
      throw ConfigError(path + it.key(), "unknown option (see config/README.md)");
}

const json* member(const json& object, const char* key) {
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json& object_at(const json& object, const char* key, const std::string& path) {
  const json* value = member(object, key);
  if (!value->is_object()) throw ConfigError(path + key, "must be an object");
  return *value;
}

std::string string_at(const json& value, const std::string& field) {
  if (!value.is_string()) throw ConfigError(field, "must be a string");
  return value.get<std::string>();
}

long long integer_at(const json& value, const std::string& field, long long min, long long max) {
  if (!value.is_number_integer() && !value.is_number_unsigned())
    throw ConfigError(field, "must be an integer");
  const long long v = value.get<long long>();
  if (v < min || v > max)
    throw ConfigError(field, "must be in [" + std::to_string(min) + ", " + std::to_string(max) +
                                 "], got " + std::to_string(v));
  return v;
}

DeviceConfig parse_device(const json& object, const std::string& path, bool camera) {
  DeviceConfig device;
  if (camera)
    reject_unknown(object, path, {"type", "options", "range_calibration"});
  else
    reject_unknown(object, path, {"type", "options"});
  if (const json* v = member(object, "type")) device.type = string_at(*v, path + "type");
  const bool known = device.type == "simulated" || (camera && device.type == "replay");
  if (!known)
    throw ConfigError(path + "type",
                      "unknown device type '" + device.type + "' (use " +
                          (camera ? "\"simulated\" or \"replay\")" : "\"simulated\")"));
  if (const json* v = member(object, "options")) {
    if (!v->is_object()) throw ConfigError(path + "options", "must be an object");
    device.options = *v;
  }
  if (const json* v = member(object, "range_calibration"))
    device.range_calibration = string_at(*v, path + "range_calibration");
  return device;
}

}  // namespace

void parse_listen(const std::string& text, const std::string& field, DaemonConfig& config) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw ConfigError(field, "must be host:port, e.g. 127.0.0.1:8080, got '" + text + "'");
  const std::string port = text.substr(colon + 1);
  char* end = nullptr;
  const long value = std::strtol(port.c_str(), &end, 10);
  if (*end != '\0' || value < 0 || value > 65535)
    throw ConfigError(field, "port must be an integer in [0, 65535], got '" + port + "'");
  std::string host = text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  config.host = host;
  config.port = static_cast<int>(value);
}

DaemonConfig parse_config(const json& document) {
  if (!document.is_object()) throw ConfigError("(root)", "must be a JSON object");
  DaemonConfig config;
  reject_unknown(
      document, "",
      {"listen", "data_dir", "token", "log", "http", "devices", "localization", "store"});
  if (const json* v = member(document, "listen"))
    parse_listen(string_at(*v, "listen"), "listen", config);
  if (const json* v = member(document, "data_dir")) {
    config.data_dir = string_at(*v, "data_dir");
    if (config.data_dir.empty()) throw ConfigError("data_dir", "must not be empty");
  }
  if (const json* v = member(document, "token")) config.token = string_at(*v, "token");
  if (member(document, "log")) {
    const json& log = object_at(document, "log", "");
    reject_unknown(log, "log.", {"format", "level"});
    if (const json* v = member(log, "format")) {
      const std::string f = string_at(*v, "log.format");
      if (f == "text")
        config.log_format = LogFormat::text;
      else if (f == "json")
        config.log_format = LogFormat::json;
      else
        throw ConfigError("log.format", "must be \"text\" or \"json\", got '" + f + "'");
    }
    if (const json* v = member(log, "level")) {
      config.log_level = string_at(*v, "log.level");
      static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error", "off"};
      if (!levels.count(config.log_level))
        throw ConfigError("log.level", "must be one of trace, debug, info, warn, error, off");
    }
  }
  if (member(document, "http")) {
    const json& http = object_at(document, "http", "");
    reject_unknown(http, "http.",
                   {"threads", "body_limit_bytes", "header_timeout_ms", "keep_alive_timeout_ms"});
    if (const json* v = member(http, "threads"))
      config.http.threads = static_cast<int>(integer_at(*v, "http.threads", 1, 64));
    if (const json* v = member(http, "body_limit_bytes"))
      config.http.body_limit_bytes =
          static_cast<std::size_t>(integer_at(*v, "http.body_limit_bytes", 1024, 1ll << 30));
    if (const json* v = member(http, "header_timeout_ms"))
      config.http.header_timeout_ms =
          static_cast<int>(integer_at(*v, "http.header_timeout_ms", 100, 600000));
    if (const json* v = member(http, "keep_alive_timeout_ms"))
      config.http.keep_alive_timeout_ms =
          static_cast<int>(integer_at(*v, "http.keep_alive_timeout_ms", 100, 3600000));
  }
  if (member(document, "devices")) {
    const json& devices = object_at(document, "devices", "");
    reject_unknown(devices, "devices.", {"workers", "timeout_ms", "settle_ms", "camera", "robot"});
    if (const json* v = member(devices, "workers"))
      config.device_workers = static_cast<int>(integer_at(*v, "devices.workers", 1, 64));
    if (const json* v = member(devices, "timeout_ms"))
      config.device_timeout_ms = static_cast<int>(integer_at(*v, "devices.timeout_ms", 10, 600000));
    if (const json* v = member(devices, "settle_ms"))
      config.settle_ms = static_cast<int>(integer_at(*v, "devices.settle_ms", 0, 60000));
    if (member(devices, "camera"))
      config.camera =
          parse_device(object_at(devices, "camera", "devices."), "devices.camera.", true);
    if (member(devices, "robot"))
      config.robot = parse_device(object_at(devices, "robot", "devices."), "devices.robot.", false);
    if (!config.camera.range_calibration.empty()) {
      // Read now, so a missing or malformed file stops the daemon at start.
      try {
        config.range_calibration = std::make_shared<const RangeCalibration>(
            read_range_calibration_file(config.camera.range_calibration, "file"));
      } catch (const std::invalid_argument& e) {
        throw ConfigError("devices.camera.range_calibration", e.what());
      }
    }
  }
  if (member(document, "localization")) {
    const json& localization = object_at(document, "localization", "");
    reject_unknown(localization, "localization.", {"detector", "model"});
    if (const json* v = member(localization, "detector")) {
      config.localization.detector = string_at(*v, "localization.detector");
      if (config.localization.detector != "color" && config.localization.detector != "dnn")
        throw ConfigError("localization.detector", "must be \"color\" or \"dnn\", got '" +
                                                       config.localization.detector + "'");
    }
    if (const json* v = member(localization, "model"))
      config.localization.model = string_at(*v, "localization.model");
    if (config.localization.detector == "dnn" && config.localization.model.empty())
      throw ConfigError(
          "localization.model",
          "the dnn detector needs the ONNX model file (e.g. models/peach_detector.onnx)");
  }
  if (member(document, "store")) {
    const json& store = object_at(document, "store", "");
    reject_unknown(store, "store.", {"synchronous"});
    if (const json* v = member(store, "synchronous")) {
      config.synchronous = string_at(*v, "store.synchronous");
      if (config.synchronous != "FULL" && config.synchronous != "NORMAL")
        throw ConfigError("store.synchronous", "must be \"FULL\" or \"NORMAL\"");
    }
  }
  return config;
}

DaemonConfig load_config_file(const std::string& path) {
  json document;
  try {
    document = read_json_file(path);
  } catch (const JsonFileError& e) {
    throw ConfigError("--config", e.what());
  }
  return parse_config(document);
}

void apply_environment(DaemonConfig& config) {
  if (const char* v = std::getenv("HANDEYE_LISTEN"); v && *v)
    parse_listen(v, "HANDEYE_LISTEN", config);
  if (const char* v = std::getenv("HANDEYE_DATA_DIR"); v && *v) config.data_dir = v;
  if (const char* v = std::getenv("HANDEYE_TOKEN")) config.token = v;
}

}  // namespace handeye::server
