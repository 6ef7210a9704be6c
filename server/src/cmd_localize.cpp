// `handeye localize --color IMG --depth DEPTH.png --intrinsics K.json --hand-eye RESULT.json
//  [--pose x,y,z,a,b,c --rotation CONV --length mm|m --angle deg|rad] [--detector color|dnn
//  --model PATH] [--overlay OUT.png]`: the peaches of one registered colour + depth capture as
// the localization document (docs/localization.md) on stdout.
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "cli_input.hpp"
#include "command.hpp"
#include "handeye/api/localization_document.hpp"
#include "handeye/core/color_peach_detector.hpp"
#include "handeye/core/dnn_peach_detector.hpp"
#include "handeye/core/peach_localization.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kUsage =
    "usage: handeye localize --color IMG --depth DEPTH.png --intrinsics K.json --hand-eye "
    "RESULT.json\n"
    "                        [--pose x,y,z,a,b,c --rotation CONV --length mm|m --angle deg|rad]\n"
    "                        [--detector color|dnn --model PATH] [--overlay OUT.png]\n"
    "  --color IMG          8-bit colour image registered to the depth image\n"
    "  --depth DEPTH.png    16-bit depth in mm, 0 = invalid\n"
    "  --intrinsics FILE    JSON: width, height, fx, fy, cx, cy and optional k1, k2, p1, p2, k3\n"
    "  --hand-eye FILE      a hand-eye result document (camera_to_end)\n"
    "  --pose LIST          robot flange pose at capture (end_to_base), comma separated\n"
    "  --rotation CONV      pose rotation convention (default Rz*Ry*Rx)\n"
    "  --length, --angle    units of the pose and of the output (default mm, deg)\n"
    "  --detector NAME      color (default) or dnn (needs --model, an ONNX file)\n"
    "  --overlay OUT.png    write the colour image with boxes, ids and fitted outlines\n"
    "exit 2 with the reason on stderr when the input is bad\n";

int run(const std::vector<std::string>& args) {
  std::string color_path, depth_path, intrinsics_path, hand_eye_path, pose_text, overlay_path;
  std::string detector_name = "color", model_path;
  PoseFormat format;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    }
    if (i + 1 >= args.size()) throw InputError(a + ": needs a value (or unknown option)");
    const std::string& v = args[++i];
    if (a == "--color")
      color_path = v;
    else if (a == "--depth")
      depth_path = v;
    else if (a == "--intrinsics")
      intrinsics_path = v;
    else if (a == "--hand-eye")
      hand_eye_path = v;
    else if (a == "--pose")
      pose_text = v;
    else if (a == "--overlay")
      overlay_path = v;
    else if (a == "--detector")
      detector_name = v;
    else if (a == "--model")
      model_path = v;
    else if (a == "--rotation") {
      const auto r = parse_rotation_convention(v);
      if (!r) throw InputError("--rotation: unknown convention '" + v + "'");
      format.rotation = *r;
    } else if (a == "--length") {
      const auto u = parse_length_unit(v);
      if (!u) throw InputError("--length: expected mm or m, got '" + v + "'");
      format.units.length = *u;
    } else if (a == "--angle") {
      const auto u = parse_angle_unit(v);
      if (!u) throw InputError("--angle: expected deg or rad, got '" + v + "'");
      format.units.angle = *u;
    } else {
      throw InputError("unknown option " + a);
    }
  }
  if (color_path.empty()) throw InputError("--color: required");
  if (depth_path.empty()) throw InputError("--depth: required");
  if (intrinsics_path.empty()) throw InputError("--intrinsics: required");
  if (hand_eye_path.empty())
    throw InputError(
        "--hand-eye: required (a hand-eye result document; in the daemon, activate "
        "a calibration with POST /v1/calibrations/{id}/activate)");

  Frame frame;
  frame.color = cv::imread(color_path, cv::IMREAD_COLOR);
  if (frame.color.empty()) throw InputError("--color: cannot read an image from " + color_path);
  frame.depth = cv::imread(depth_path, cv::IMREAD_ANYDEPTH);
  if (frame.depth.empty()) throw InputError("--depth: cannot read an image from " + depth_path);
  if (frame.depth.type() != CV_16UC1)
    throw InputError("--depth: " + depth_path + " is not a 16-bit single-channel PNG (mm)");
  frame.camera = read_intrinsics(intrinsics_path, "--intrinsics");
  if (frame.color.size() != frame.depth.size() || frame.depth.cols != frame.camera.width ||
      frame.depth.rows != frame.camera.height)
    throw InputError("--color, --depth and --intrinsics must have one size (color " +
                     std::to_string(frame.color.cols) + "x" + std::to_string(frame.color.rows) +
                     ", depth " + std::to_string(frame.depth.cols) + "x" +
                     std::to_string(frame.depth.rows) + ", intrinsics " +
                     std::to_string(frame.camera.width) + "x" +
                     std::to_string(frame.camera.height) + ")");
  const auto hand_eye =
      api::camera_to_end_from_result_document(read_json(hand_eye_path, "--hand-eye"));
  if (!hand_eye.ok())
    throw InputError("--hand-eye " + hand_eye_path + ": " + api::format_errors(hand_eye.errors));

  std::optional<Eigen::Isometry3d> end_to_base;
  if (!pose_text.empty()) {
    const std::vector<double> pose = parse_number_list(pose_text, "--pose");
    if (pose.size() != pose_size(format.rotation))
      throw InputError("--pose: " + std::to_string(pose.size()) + " values, " +
                       std::string(to_string(format.rotation)) + " needs " +
                       std::to_string(pose_size(format.rotation)));
    end_to_base = pose_to_transform(pose, format);
  }

  std::unique_ptr<PeachDetector> detector;
  if (detector_name == "color") {
    detector = std::make_unique<ColorPeachDetector>();
  } else if (detector_name == "dnn") {
    DnnPeachDetectorOptions o;
    o.model_path = model_path;
    try {
      detector = std::make_unique<DnnPeachDetector>(o);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--model: ") + e.what());
    }
  } else {
    throw InputError("--detector: expected color or dnn, got '" + detector_name + "'");
  }

  const PeachLocalization result = localize_peaches(frame, *detector, *hand_eye.value, end_to_base);
  std::optional<Eigen::Isometry3d> camera_to_base;
  if (end_to_base) camera_to_base = *end_to_base * *hand_eye.value;
  std::printf(
      "%s\n",
      api::to_pretty_text(api::localization_to_json(result, format, camera_to_base)).c_str());
  if (!overlay_path.empty() &&
      !cv::imwrite(overlay_path, draw_localization_overlay(frame.color, result, frame.camera)))
    throw InputError("--overlay: cannot write " + overlay_path);
  if (!result.success) {
    for (const Diagnostic& d : result.diagnostics)
      if (d.severity == Severity::error)
        std::fprintf(stderr, "handeye localize: %s%s%s\n", d.field.c_str(),
                     d.field.empty() ? "" : ": ", d.message.c_str());
    return kExitInvalidInput;
  }
  return kExitOk;
}

int run_checked(const std::vector<std::string>& args) {
  try {
    return run(args);
  } catch (const InputError& e) {
    std::fprintf(stderr, "handeye localize: %s\n", e.what());
    return kExitInvalidInput;
  }
}

const CommandRegistrar kRegistrar{
    {"localize", "locate peaches in a colour + depth capture (sphere centres, camera/end/base)",
     run_checked}};

}  // namespace
}  // namespace handeye::cli
