// examples/calibrate.sh and examples/localize.sh, run as a user would (sh, curl, jq: all in
// scripts/install-deps.sh) against a daemon on an ephemeral port: each must exit 0 and print its
// document as the last line, and the documents must hold what the simulator's truth says.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "server/daemon_flow.hpp"

using handeye::test::DaemonProcess;
using nlohmann::json;

namespace {

struct ScriptRun {
  int exit_code = -1;
  std::string out, err;
  std::string last_line() const {
    std::string text = out;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    const std::size_t nl = text.rfind('\n');
    return nl == std::string::npos ? text : text.substr(nl + 1);
  }
};

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ScriptRun run_script(const std::string& script, const DaemonProcess& d,
                     const std::string& env = "") {
  const auto out = d.dir() / (script + ".out"), err = d.dir() / (script + ".err");
  const std::string command = env + " sh " HANDEYE_SOURCE_DIR "/examples/" + script +
                              " http://127.0.0.1:" + std::to_string(d.port()) + " >" +
                              out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  ScriptRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

}  // namespace

TEST_CASE("examples: calibrate.sh then localize.sh against a running daemon",
          "[daemon][examples]") {
  REQUIRE_DAEMON_BUILT();
  // The scripts' tools are install dependencies (scripts/install-deps.sh): missing is a failure.
  REQUIRE(std::system("command -v curl >/dev/null && command -v jq >/dev/null") == 0);
  DaemonProcess d;

  const ScriptRun calibrate = run_script("calibrate.sh", d);
  INFO("calibrate.sh stderr:\n" << calibrate.err);
  REQUIRE(calibrate.exit_code == 0);
  const json result = json::parse(calibrate.last_line());
  CHECK(result["success"] == true);
  handeye::test::check_against_truth(d, result);
  CHECK(d.get("/v1/active").status == 200);

  const auto overlay = d.dir() / "peaches.png";
  const ScriptRun localize = run_script("localize.sh", d, "OVERLAY=" + overlay.string());
  INFO("localize.sh stderr:\n" << localize.err);
  REQUIRE(localize.exit_code == 0);
  const json located = json::parse(localize.last_line());
  CHECK(located["success"] == true);
  CHECK(located["peaches"].size() >= 3);
  for (const json& p : located["peaches"]) CHECK(p["center_base"].is_array());
  CHECK(slurp(overlay).substr(1, 3) == "PNG");

  // A failure is an exit status, not a silent success: nothing listens on port 1.
  const std::string dead = "sh " HANDEYE_SOURCE_DIR
                           "/examples/localize.sh http://127.0.0.1:1 "
                           ">/dev/null 2>&1";
  const int status = std::system(dead.c_str());
  CHECK(WEXITSTATUS(status) != 0);
}
