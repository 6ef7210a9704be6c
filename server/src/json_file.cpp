#include "json_file.hpp"

#include <fstream>
#include <sstream>

namespace handeye::server {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw JsonFileError("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw JsonFileError("'" + path + "' is not valid JSON: " + e.what());
  }
}

}  // namespace handeye::server
