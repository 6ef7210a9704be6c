#pragma once
// The daemon's configuration: one JSON file (config/handeye.json, documented in
// config/README.md) plus the environment overrides HANDEYE_LISTEN, HANDEYE_DATA_DIR and
// HANDEYE_TOKEN. Parsing never guesses: an unknown key or a wrong type is a ConfigError naming
// the field.
#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "handeye/core/range_calibration.hpp"

namespace handeye::server {

struct ConfigError : std::runtime_error {
  ConfigError(const std::string& field, const std::string& reason)
      : std::runtime_error(field + ": " + reason), field(field) {}
  std::string field;
};

enum class LogFormat { text, json };

struct HttpConfig {
  int threads = 2;                         // event-loop threads
  std::size_t body_limit_bytes = 8 << 20;  // larger bodies get 413
  int header_timeout_ms = 10000;           // to receive a whole request once it started
  int keep_alive_timeout_ms = 30000;       // idle time between requests on one connection
};

struct DeviceConfig {
  std::string type = "simulated";                     // "simulated" | "replay" (camera only)
  nlohmann::json options = nlohmann::json::object();  // passed to the device's own settings
  // Camera only: the TOF range calibration file (range_calibration_document.hpp); empty = none.
  std::string range_calibration;
};

struct LocalizationConfig {
  std::string detector = "color";  // "color" | "dnn"
  std::string model;               // dnn: the ONNX model file (docs/localization.md)
};

struct DaemonConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = any free port (written to --port-file)
  std::string data_dir = "data";
  std::string token;  // empty = no authentication
  LogFormat log_format = LogFormat::text;
  std::string log_level = "info";
  HttpConfig http;
  int device_workers = 2;         // threads doing device I/O, never the event loop
  int device_timeout_ms = 10000;  // every device call
  int settle_ms = 0;              // wait after each robot move before capturing
  DeviceConfig camera;
  DeviceConfig robot;
  LocalizationConfig localization;
  // Read from camera.range_calibration at parse time; applied to every frame before board
  // detection and peach localization (the stored frame files stay as the camera gave them).
  std::shared_ptr<const RangeCalibration> range_calibration;
  std::string synchronous = "FULL";  // SQLite PRAGMA synchronous: "FULL" | "NORMAL"
};

// Splits "host:port"; throws ConfigError naming `field`.
void parse_listen(const std::string& text, const std::string& field, DaemonConfig& config);

// Reads the JSON document. Throws ConfigError.
DaemonConfig parse_config(const nlohmann::json& document);
DaemonConfig load_config_file(const std::string& path);
// Applies HANDEYE_LISTEN, HANDEYE_DATA_DIR and HANDEYE_TOKEN when set.
void apply_environment(DaemonConfig& config);

}  // namespace handeye::server
