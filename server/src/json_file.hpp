#pragma once
// A whole file read as one JSON value, for the daemon's configuration and the files it names.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace handeye::server {

// what(): "cannot read 'PATH'" or "'PATH' is not valid JSON: ..."; callers put the option first.
struct JsonFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

nlohmann::json read_json_file(const std::string& path);

}  // namespace handeye::server
