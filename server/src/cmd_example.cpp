// `handeye example-problem` and `handeye example-tcp`: realistic documents with their ground
// truth, from the seeded synthetic generators, for trying the solver and for the examples/.
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "command.hpp"
#include "handeye/api/problem_document.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/api/tcp_document.hpp"
#include "handeye/core/synthetic_hand_eye.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kProblemUsage =
    "usage: handeye example-problem [--seed N] [--captures M] [--gross-touch INDEX:DX,DY,DZ ...]\n"
    "                               [--rotation CONV] [--length mm|m] [--angle deg|rad]\n"
    "\n"
    "Prints a paper-protocol problem document (section 2.2: the four board corners touched,\n"
    "M captures, default 8, with realistic touch and TOF noise) with its ground truth in a\n"
    "top-level \"truth\" object, which the solver accepts and ignores.\n"
    "\n"
    "  --seed N                   generator seed (default 1)\n"
    "  --gross-touch I:DX,DY,DZ   add a gross error (millimetres) to the touch of board circle I;\n"
    "                             repeatable\n"
    "  --rotation CONV            Rx*Ry*Rz, Rz*Ry*Rx (default), kuka-abc, Rz*Ry*Rz, rotvec,\n"
    "                             quaternion\n"
    "  --length mm|m, --angle deg|rad   units of the document (default mm, deg)\n";

constexpr const char* kTcpUsage =
    "usage: handeye example-tcp [--seed N] [--poses M] [--noise MM] [--tilt DEG]\n"
    "                           [--rotation CONV] [--length mm|m] [--angle deg|rad]\n"
    "\n"
    "Prints a TCP document: M (default 4) flange poses touching one point, tilted by up to DEG\n"
    "(default 30) about different axes, touch noise MM (default 0.1) 1σ per axis, with the truth\n"
    "(tcp_in_end, point_in_base) in \"truth\".\n";

struct CommonArgs {
  std::uint64_t seed = 1;
  PoseFormat format;
};

bool parse_number(const std::string& text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(text, &used);
    return used == text.size() && std::isfinite(out);
  } catch (const std::exception&) {
    return false;
  }
}

bool parse_count(const std::string& text, long long& out) {
  try {
    std::size_t used = 0;
    out = std::stoll(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

// Options shared by both commands. Returns false (message printed) on a bad one; `handled`
// tells whether args[i] was one of them.
bool common_option(const std::string& command, const std::vector<std::string>& args, std::size_t& i,
                   CommonArgs& common, bool& handled) {
  handled = true;
  const std::string& a = args[i];
  if (a != "--seed" && a != "--rotation" && a != "--length" && a != "--angle") {
    handled = false;
    return true;
  }
  if (i + 1 >= args.size()) {
    std::fprintf(stderr, "handeye %s: %s needs a value\n", command.c_str(), a.c_str());
    return false;
  }
  const std::string& value = args[++i];
  if (a == "--seed") {
    long long n = 0;
    if (!parse_count(value, n) || n < 0) {
      std::fprintf(stderr, "handeye %s: --seed: expected a non-negative integer, got '%s'\n",
                   command.c_str(), value.c_str());
      return false;
    }
    common.seed = static_cast<std::uint64_t>(n);
  } else if (a == "--rotation") {
    const std::optional<RotationConvention> c = parse_rotation_convention(value);
    if (!c) {
      std::fprintf(stderr, "handeye %s: --rotation: unknown convention '%s'\n", command.c_str(),
                   value.c_str());
      return false;
    }
    common.format.rotation = *c;
  } else if (a == "--length") {
    const std::optional<LengthUnit> u = parse_length_unit(value);
    if (!u) {
      std::fprintf(stderr, "handeye %s: --length: must be mm or m, got '%s'\n", command.c_str(),
                   value.c_str());
      return false;
    }
    common.format.units.length = *u;
  } else {
    const std::optional<AngleUnit> u = parse_angle_unit(value);
    if (!u) {
      std::fprintf(stderr, "handeye %s: --angle: must be deg or rad, got '%s'\n", command.c_str(),
                   value.c_str());
      return false;
    }
    common.format.units.angle = *u;
  }
  return true;
}

bool check_format(const std::string& command, const CommonArgs& common, bool angle_given) {
  if (common.format.rotation == RotationConvention::rotvec &&
      common.format.units.angle == AngleUnit::degree) {
    if (angle_given) {
      std::fprintf(stderr, "handeye %s: rotvec is always in radians: use --angle rad\n",
                   command.c_str());
      return false;
    }
  }
  return true;
}

// "19:10,10,10" -> circle 19, (10, 10, 10) mm.
bool parse_gross(const std::string& text, int& index, Eigen::Vector3d& offset) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) return false;
  long long n = 0;
  if (!parse_count(text.substr(0, colon), n) || n < 0 || n > 1000000) return false;
  index = static_cast<int>(n);
  std::string rest = text.substr(colon + 1);
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = rest.find(',');
    if ((k < 2) != (comma != std::string::npos)) return false;
    if (!parse_number(k < 2 ? rest.substr(0, comma) : rest, offset[k])) return false;
    if (k < 2) rest = rest.substr(comma + 1);
  }
  return true;
}

Eigen::Isometry3d in_length_unit(Eigen::Isometry3d transform_mm, LengthUnit unit) {
  transform_mm.translation() /= millimetres_per(unit);
  return transform_mm;
}

int run_problem(const std::vector<std::string>& args) {
  CommonArgs common;
  SyntheticHandEyeSpec spec;
  bool angle_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kProblemUsage, stdout);
      return kExitOk;
    }
    bool handled = false;
    angle_given = angle_given || a == "--angle";
    if (!common_option("example-problem", args, i, common, handled)) return kExitInvalidInput;
    if (handled) continue;
    if ((a == "--captures" || a == "--gross-touch") && i + 1 >= args.size()) {
      std::fprintf(stderr, "handeye example-problem: %s needs a value\n", a.c_str());
      return kExitInvalidInput;
    }
    if (a == "--captures") {
      long long n = 0;
      if (!parse_count(args[++i], n) || n < 1 || n > 1000) {
        std::fprintf(stderr, "handeye example-problem: --captures: expected 1..1000, got '%s'\n",
                     args[i].c_str());
        return kExitInvalidInput;
      }
      spec.captures = static_cast<int>(n);
    } else if (a == "--gross-touch") {
      int index = 0;
      Eigen::Vector3d offset;
      if (!parse_gross(args[++i], index, offset)) {
        std::fprintf(stderr,
                     "handeye example-problem: --gross-touch: expected INDEX:DX,DY,DZ (board "
                     "circle index, millimetres), got '%s'\n",
                     args[i].c_str());
        return kExitInvalidInput;
      }
      spec.gross_errors_mm[index] = offset;
    } else {
      std::fprintf(stderr, "handeye example-problem: unknown option '%s'\n\n%s", a.c_str(),
                   kProblemUsage);
      return kExitInvalidInput;
    }
  }
  if (common.format.rotation == RotationConvention::rotvec && !angle_given)
    common.format.units.angle = AngleUnit::radian;
  if (!check_format("example-problem", common, angle_given)) return kExitInvalidInput;
  spec.seed = common.seed;
  spec.format = common.format;

  SyntheticHandEye synthetic;
  try {
    synthetic = make_synthetic_hand_eye(spec);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "handeye example-problem: %s\n", e.what());
    return kExitInvalidInput;
  }
  api::ProblemDocument doc;
  doc.problem = synthetic.problem;
  doc.description = "synthetic paper-protocol problem (handeye example-problem --seed " +
                    std::to_string(spec.seed) + ")";
  api::Json gross = api::Json::array();
  for (const auto& [index, offset] : spec.gross_errors_mm)
    gross.push_back({{"index", index}, {"offset_mm", {offset.x(), offset.y(), offset.z()}}});
  const LengthUnit unit = spec.format.units.length;
  doc.truth = {{"camera_to_end",
                api::transform_to_json(in_length_unit(synthetic.camera_to_end, unit), spec.format)},
               {"board_to_base",
                api::transform_to_json(in_length_unit(synthetic.board_to_base, unit), spec.format)},
               {"seed", spec.seed},
               {"gross_touch", gross},
               {"noise",
                {{"camera_sigma_xy_mm", spec.camera_sigma_xy_mm},
                 {"camera_sigma_z_mm", spec.camera_sigma_z_mm},
                 {"touch_sigma_mm", spec.touch_sigma_mm}}}};
  std::printf("%s\n", api::to_pretty_text(api::problem_document_to_json(doc)).c_str());
  return kExitOk;
}

int run_tcp(const std::vector<std::string>& args) {
  CommonArgs common;
  long long poses = 4;
  double noise_mm = 0.1, tilt_deg = 30.0;
  bool angle_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kTcpUsage, stdout);
      return kExitOk;
    }
    bool handled = false;
    angle_given = angle_given || a == "--angle";
    if (!common_option("example-tcp", args, i, common, handled)) return kExitInvalidInput;
    if (handled) continue;
    if ((a == "--poses" || a == "--noise" || a == "--tilt") && i + 1 >= args.size()) {
      std::fprintf(stderr, "handeye example-tcp: %s needs a value\n", a.c_str());
      return kExitInvalidInput;
    }
    if (a == "--poses") {
      if (!parse_count(args[++i], poses) || poses < 3 || poses > 1000) {
        std::fprintf(stderr, "handeye example-tcp: --poses: expected 3..1000, got '%s'\n",
                     args[i].c_str());
        return kExitInvalidInput;
      }
    } else if (a == "--noise") {
      if (!parse_number(args[++i], noise_mm) || noise_mm < 0) {
        std::fprintf(stderr, "handeye example-tcp: --noise: expected millimetres >= 0, got '%s'\n",
                     args[i].c_str());
        return kExitInvalidInput;
      }
    } else if (a == "--tilt") {
      if (!parse_number(args[++i], tilt_deg) || tilt_deg < 0 || tilt_deg > 80) {
        std::fprintf(stderr, "handeye example-tcp: --tilt: expected 0..80 degrees, got '%s'\n",
                     args[i].c_str());
        return kExitInvalidInput;
      }
    } else {
      std::fprintf(stderr, "handeye example-tcp: unknown option '%s'\n\n%s", a.c_str(), kTcpUsage);
      return kExitInvalidInput;
    }
  }
  if (common.format.rotation == RotationConvention::rotvec && !angle_given)
    common.format.units.angle = AngleUnit::radian;
  if (!check_format("example-tcp", common, angle_given)) return kExitInvalidInput;

  // A needle about 180 mm long, slightly off the flange axis; the board point 600 mm out.
  std::mt19937_64 rng(common.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Vector3d tcp_mm(4.0 * u(rng), 4.0 * u(rng), 180.0 + 20.0 * u(rng));
  const Eigen::Vector3d point_mm(600.0 + 50.0 * u(rng), 50.0 * u(rng), 20.0 + 5.0 * u(rng));
  const Eigen::Matrix3d down =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const double mm = millimetres_per(common.format.units.length);
  api::TcpDocument doc;
  doc.problem.format = common.format;
  for (long long j = 0; j < poses; ++j) {
    // Tilt axes spread around the vertical so the orientations differ about two axes.
    const double azimuth =
        2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(poses) + 0.2 * u(rng);
    const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0.0);
    Eigen::Isometry3d end_to_base = Eigen::Isometry3d::Identity();
    end_to_base.linear() =
        (Eigen::AngleAxisd(tilt_deg * std::numbers::pi / 180.0 * (0.75 + 0.25 * u(rng)), axis) *
         Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitZ()))
            .toRotationMatrix() *
        down;
    end_to_base.translation() = point_mm - end_to_base.linear() * tcp_mm +
                                noise_mm * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    std::vector<double> pose = transform_to_pose(end_to_base, common.format);
    doc.problem.poses.push_back({"t" + std::to_string(j + 1), pose});
  }
  doc.description = "synthetic TCP four-point calibration (handeye example-tcp --seed " +
                    std::to_string(common.seed) + ")";
  doc.truth = {{"tcp_in_end", {tcp_mm.x() / mm, tcp_mm.y() / mm, tcp_mm.z() / mm}},
               {"point_in_base", {point_mm.x() / mm, point_mm.y() / mm, point_mm.z() / mm}},
               {"touch_sigma_mm", noise_mm},
               {"seed", common.seed}};
  std::printf("%s\n", api::to_pretty_text(api::tcp_document_to_json(doc)).c_str());
  return kExitOk;
}

const CommandRegistrar problem_registrar({"example-problem",
                                          "print a synthetic paper-protocol problem document",
                                          run_problem});
const CommandRegistrar tcp_registrar({"example-tcp", "print a synthetic TCP document", run_tcp});

}  // namespace
}  // namespace handeye::cli
