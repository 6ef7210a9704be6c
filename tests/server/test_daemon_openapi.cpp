// The server's route table and openapi.yaml agree both ways: every route is documented and
// every documented path + method is served.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "server/daemon_process.hpp"
#include "support/skip.hpp"

namespace {

// "METHOD /path" of every operation under `paths:` (2-space path keys, 4-space method keys).
std::set<std::string> spec_operations(const std::string& file) {
  std::ifstream in(file);
  std::set<std::string> out;
  std::string line, path;
  bool in_paths = false;
  while (std::getline(in, line)) {
    if (line.rfind("paths:", 0) == 0) {
      in_paths = true;
      continue;
    }
    if (!in_paths) continue;
    if (!line.empty() && line[0] != ' ' && line[0] != '#') break;  // next top-level key
    if (line.rfind("  /", 0) == 0 && line.back() == ':') {
      path = line.substr(2, line.size() - 3);
      continue;
    }
    static const char* methods[] = {"get", "put", "post", "delete", "patch"};
    for (const char* m : methods) {
      const std::string key = std::string("    ") + m + ":";
      if (line == key) {
        std::string upper = m;
        for (char& c : upper) c = static_cast<char>(std::toupper(c));
        out.insert(upper + " " + path);
      }
    }
  }
  return out;
}

std::set<std::string> server_routes() {
  const std::string command = handeye::test::handeye_executable().string() +
                              " serve --config " HANDEYE_SOURCE_DIR
                              "/config/handeye.json --list-routes";
  std::set<std::string> out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) {
    std::string line(buffer);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (!line.empty()) out.insert(line);
  }
  ::pclose(pipe);
  return out;
}

}  // namespace

TEST_CASE("daemon: openapi.yaml documents exactly the served routes", "[daemon][openapi]") {
  if (!std::filesystem::exists(handeye::test::handeye_executable()))
    HANDEYE_SKIP("the handeye executable is not built");
  const std::set<std::string> spec = spec_operations(HANDEYE_SOURCE_DIR "/openapi.yaml");
  const std::set<std::string> served = server_routes();
  REQUIRE(served.size() > 20);
  REQUIRE(spec.size() > 20);
  for (const std::string& route : served) {
    INFO("served but not in openapi.yaml: " << route);
    CHECK(spec.count(route) == 1);
  }
  for (const std::string& op : spec) {
    INFO("in openapi.yaml but not served: " << op);
    CHECK(served.count(op) == 1);
  }
}
