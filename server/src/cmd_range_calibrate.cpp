// `handeye range-calibrate --out FILE [--board FILE] [--falloff-exponent P] [--reference-mm R]
//  DIR...`: the TOF range calibration (core/range_calibration.hpp) of one camera from board
// captures in the replay format, written as the JSON file the daemon's
// devices.camera.range_calibration option reads (config/README.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_input.hpp"
#include "command.hpp"
#include "handeye/core/board_detection.hpp"
#include "handeye/core/range_calibration.hpp"
#include "handeye/drivers/device_error.hpp"
#include "handeye/drivers/frame_store.hpp"
#include "range_calibration_document.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kUsage =
    "usage: handeye range-calibrate --out FILE [--board FILE] [--falloff-exponent P]\n"
    "                               [--reference-mm R] DIR...\n"
    "  DIR                  a frame directory (intensity.png, depth.png, intrinsics) or a\n"
    "                       recording holding frame_* directories; board captures over the\n"
    "                       working range, tilted and across the image (docs/bench.md)\n"
    "  --out FILE           the range calibration JSON to write\n"
    "  --board FILE         board document (docs/vision.md); default: the default board\n"
    "  --falloff-exponent P the camera's amplitude falloff: intensity ~ reflectance / range^P\n"
    "                       (default 2; the simulated TM460-E2: 1)\n"
    "  --reference-mm R     range the amplitude is normalised to (default 500)\n"
    "prints the fit report; exit 2 with the reason on stderr when the input is bad\n";

// The frame directories under `dir`: itself when it holds a frame, else its frame_* entries.
std::vector<std::filesystem::path> frame_directories(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "depth.png")) return {dir};
  std::vector<std::filesystem::path> out;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.is_directory() && e.path().filename().string().rfind("frame_", 0) == 0)
        out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir.string() + ": neither a frame directory nor a recording");
  return out;
}

int range_calibrate(const std::vector<std::string>& args) {
  std::string out_path, board_path;
  std::vector<std::string> dirs;
  RangeCalibrationOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      return kExitOk;
    } else if (a == "--out" && has_value) {
      out_path = args[++i];
    } else if (a == "--board" && has_value) {
      board_path = args[++i];
    } else if ((a == "--falloff-exponent" || a == "--reference-mm") && has_value) {
      const std::vector<double> v = parse_number_list(args[++i], a.c_str());
      if (v.size() != 1) {
        std::fprintf(stderr, "handeye range-calibrate: %s: one number\n%s", a.c_str(), kUsage);
        return kExitInvalidInput;
      }
      (a == "--falloff-exponent" ? options.amplitude_falloff_exponent
                                 : options.amplitude_reference_mm) = v[0];
    } else if (!a.empty() && a[0] != '-') {
      dirs.push_back(a);
    } else {
      std::fprintf(stderr, "handeye range-calibrate: unknown or incomplete option '%s'\n%s",
                   a.c_str(), kUsage);
      return kExitInvalidInput;
    }
  }
  try {
    if (out_path.empty()) throw InputError("--out: required");
    if (dirs.empty()) throw InputError("DIR: give at least one directory of board captures");
    BoardSpec spec;
    if (!board_path.empty()) spec = read_board_spec(board_path, "--board");
    std::vector<Frame> frames;
    for (const std::string& d : dirs)
      for (const auto& f : frame_directories(d))
        frames.push_back(drivers::read_frame_directory(f).frame);
    std::vector<BoardDetection> detections;
    for (const Frame& f : frames)
      detections.push_back(detect_board(f.intensity, spec, {}, &f.camera));
    std::vector<RangeCalibrationCapture> captures;
    for (std::size_t i = 0; i < frames.size(); ++i)
      captures.push_back({&frames[i], &detections[i]});
    const RangeCalibrationFit fit = fit_range_calibration(captures, spec, options);
    std::ofstream out(out_path);
    out << server::range_calibration_to_json(fit.calibration).dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "handeye range-calibrate: --out: cannot write %s\n", out_path.c_str());
      return kExitFailure;
    }
    std::printf("%swrote %s\n", fit.report().c_str(), out_path.c_str());
    return kExitOk;
  } catch (const InputError& e) {
    std::fprintf(stderr, "handeye range-calibrate: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "handeye range-calibrate: %s\n", e.what());
  } catch (const drivers::DeviceError& e) {
    std::fprintf(stderr, "handeye range-calibrate: %s\n", e.what());
  }
  return kExitInvalidInput;
}

const CommandRegistrar registrar({"range-calibrate",
                                  "TOF range calibration from board captures (JSON)",
                                  range_calibrate});

}  // namespace
}  // namespace handeye::cli
