// The TOF range calibration end to end: `handeye range-calibrate` on board captures of the
// simulated camera (replay format) writes the JSON file, the daemon reads it from
// devices.camera.range_calibration and applies it before detection and localization; bad input
// is a clear error naming the reason.
#include <catch2/catch.hpp>
#include <fstream>

#include "handeye/drivers/frame_store.hpp"
#include "handeye/drivers/simulation.hpp"
#include "server/daemon_flow.hpp"
#include "support/board_range_sweep.hpp"
#include "support/run_command.hpp"

using handeye::test::DaemonProcess;
using handeye::test::run_command;
using nlohmann::json;

namespace {

// The daemon's config overrides naming a range calibration file.
json with_range_calibration(const std::filesystem::path& file) {
  json camera = json::object();
  camera["range_calibration"] = file.string();
  json devices = json::object();
  devices["camera"] = camera;
  json config = json::object();
  config["devices"] = devices;
  return config;
}

// Why the daemon refuses to start with this range calibration file (empty if it started).
std::string start_failure(const std::filesystem::path& file) {
  try {
    DaemonProcess d(with_range_calibration(file));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("range calibration: handeye range-calibrate -> daemon devices.camera.range_calibration",
          "[daemon][range]") {
  REQUIRE_DAEMON_BUILT();
  const auto dir = handeye::test::make_temp_dir("range");
  // Board captures of the daemon's simulated camera (its renderer options), once per camera.
  const auto renderer = handeye::drivers::default_simulation().camera.renderer;
  const std::vector<handeye::Frame> frames =
      handeye::test_support::board_sweep_frames(renderer, 31337);
  handeye::drivers::FrameRecorder recorder(dir / "sweep");
  for (const handeye::Frame& f : frames) recorder.record(f);

  const std::string exe = handeye::test::handeye_executable().string();
  int status = -1;
  const std::string report =
      run_command(exe + " range-calibrate --falloff-exponent 1 --out " +
                      (dir / "range.json").string() + " " + (dir / "sweep").string() + " 2>&1",
                  status);
  INFO(report);
  REQUIRE(status == 0);
  CHECK(report.find("binned systematic RMS") != std::string::npos);
  std::ifstream in(dir / "range.json");
  const json doc = json::parse(in);
  CHECK(doc["range_calibration"] == 1);
  CHECK(doc["amplitude_falloff_exponent"] == 1.0);
  CHECK(doc["range_min_mm"].get<double>() < 500);
  CHECK(doc["range_max_mm"].get<double>() > 1100);

  // The daemon applies it: the calibration through the API still meets the issue's bounds
  // (daemon_flow.hpp), and the peaches are located.
  DaemonProcess d(with_range_calibration(dir / "range.json"));
  const json result = handeye::test::calibrate_and_activate(d);
  handeye::test::check_against_truth(d, result);
  const json truth = d.get("/v1/sim/truth").json_body();
  REQUIRE(d.post("/v1/robot/move", {{"pose", truth["picking_pose"]}}).status == 200);
  const auto localized = d.post("/v1/localize");
  INFO(localized.body.substr(0, 1000));
  REQUIRE(localized.status == 200);
  CHECK(localized.json_body()["peaches"].size() >= 3);
  std::filesystem::remove_all(dir);
}

TEST_CASE("range calibration: bad files and arguments are clear errors", "[daemon][range]") {
  REQUIRE_DAEMON_BUILT();
  const auto dir = handeye::test::make_temp_dir("range_bad");
  // A missing file stops the daemon at start, naming the option.
  const std::string missing = start_failure(dir / "none.json");
  if (missing.empty()) FAIL("the daemon started without its range calibration file");
  INFO(missing);
  CHECK(missing.find("devices.camera.range_calibration") != std::string::npos);
  CHECK(missing.find("cannot read") != std::string::npos);
  // A malformed one too.
  std::ofstream(dir / "bad.json") << R"({"range_calibration": 1, "range_min_mm": 900,
    "range_max_mm": 500, "range_coefficients": [0, 0, 0, 0], "amplitude_min": 0,
    "amplitude_max": 200, "amplitude_values": [1, 0], "amplitude_reference_mm": 500,
    "amplitude_falloff_exponent": 1})";
  const std::string malformed = start_failure(dir / "bad.json");
  if (malformed.empty()) FAIL("the daemon started with a malformed range calibration");
  INFO(malformed);
  CHECK(malformed.find("devices.camera.range_calibration") != std::string::npos);
  CHECK(malformed.find("range_min_mm < range_max_mm") != std::string::npos);
  // A version of the wrong type is the same clear error, not an exception of the JSON library.
  std::ofstream(dir / "version.json") << R"({"range_calibration": "1"})";
  const std::string version = start_failure(dir / "version.json");
  if (version.empty()) FAIL("the daemon started with a range calibration of version \"1\"");
  INFO(version);
  CHECK(version.find("devices.camera.range_calibration") != std::string::npos);
  CHECK(version.find("range_calibration: must be 1") != std::string::npos);
  const std::string exe = handeye::test::handeye_executable().string();
  int status = -1;
  std::string out =
      run_command(exe + " range-calibrate --out " + (dir / "x.json").string() + " 2>&1", status);
  CHECK(status == 2);
  CHECK(out.find("DIR: give at least one directory") != std::string::npos);
  std::filesystem::create_directories(dir / "empty");
  out = run_command(exe + " range-calibrate --out " + (dir / "x.json").string() + " " +
                        (dir / "empty").string() + " 2>&1",
                    status);
  CHECK(status == 2);
  CHECK(out.find("neither a frame directory nor a recording") != std::string::npos);
  std::filesystem::remove_all(dir);
}
