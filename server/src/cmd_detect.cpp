// `handeye detect --image IMG [--depth DEPTH.png --intrinsics K.json] [--board FILE]
//  [--lookup interpolate|plane] [--overlay OUT.png]`: the ordered circle centres of one image as
// JSON on stdout, with camera-frame points when a depth image is given.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_input.hpp"
#include "command.hpp"
#include "handeye/core/board_detection.hpp"
#include "handeye/core/depth_cloud.hpp"
#include "handeye/core/point_lookup.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kUsage =
    "usage: handeye detect --image IMG [--depth DEPTH.png --intrinsics K.json] [--board FILE]\n"
    "                      [--lookup interpolate|plane] [--overlay OUT.png]\n"
    "  --image IMG         8-bit amplitude/IR or colour image\n"
    "  --depth DEPTH.png   16-bit depth in mm, 0 = invalid (needs --intrinsics)\n"
    "  --intrinsics FILE   JSON: width, height, fx, fy, cx, cy and optional k1, k2, p1, p2, k3\n"
    "  --board FILE        board document (docs/vision.md); default: the default board\n"
    "  --lookup METHOD     2D->3D: interpolate (paper, 4 neighbours) or plane (default)\n"
    "  --overlay OUT.png   draw contours, centres and index numbers for a visual check\n"
    "prints {\"circles\": [{\"index\", \"u\", \"v\", \"diameter_px\", \"camera\": [x, y, z]}]}\n"
    "exit 2 with the reason on stderr when the board is not found or the input is bad\n";

void draw_overlay(const cv::Mat& image, const BoardSpec& spec, const BoardDetection& d,
                  const std::string& path) {
  cv::Mat out;
  const cv::Mat gray = to_gray8(image);
  cv::cvtColor(gray, out, cv::COLOR_GRAY2BGR);
  for (const DetectedCircle& c : d.circles) {
    cv::polylines(out, c.contour, true, cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
    const cv::Point p(static_cast<int>(std::lround(c.center_px.x() * 16)),
                      static_cast<int>(std::lround(c.center_px.y() * 16)));
    cv::line(out, p - cv::Point(48, 0), p + cv::Point(48, 0), cv::Scalar(0, 0, 255), 1, cv::LINE_AA,
             4);
    cv::line(out, p - cv::Point(0, 48), p + cv::Point(0, 48), cv::Scalar(0, 0, 255), 1, cv::LINE_AA,
             4);
    cv::putText(out, std::to_string(c.index),
                cv::Point(static_cast<int>(c.center_px.x() + c.diameter_px / 2.0),
                          static_cast<int>(c.center_px.y() - c.diameter_px / 2.0)),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 64, 0), 1, cv::LINE_AA);
  }
  if (d.found && d.circles.size() > 1) {
    // X (index 0 -> 1) red, Y (index 0 -> cols) blue, as the handedness rule defines them.
    auto pt = [&](int k) {
      return cv::Point(static_cast<int>(std::lround(d.circles[k].center_px.x())),
                       static_cast<int>(std::lround(d.circles[k].center_px.y())));
    };
    const int cols = spec.cols;
    cv::arrowedLine(out, pt(0), pt(1), cv::Scalar(0, 0, 255), 2, cv::LINE_AA, 0, 0.2);
    if (cols < static_cast<int>(d.circles.size()))
      cv::arrowedLine(out, pt(0), pt(cols), cv::Scalar(255, 0, 0), 2, cv::LINE_AA, 0, 0.2);
  } else if (!d.found) {
    cv::putText(out, d.error_code, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  }
  if (!cv::imwrite(path, out)) throw InputError("overlay: cannot write " + path);
}

int detect(const std::vector<std::string>& args) {
  std::string image_path, depth_path, intrinsics_path, board_path, overlay_path;
  LookupMethod method = LookupMethod::plane;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (a == "--image" && has_value) {
      image_path = args[++i];
    } else if (a == "--depth" && has_value) {
      depth_path = args[++i];
    } else if (a == "--intrinsics" && has_value) {
      intrinsics_path = args[++i];
    } else if (a == "--board" && has_value) {
      board_path = args[++i];
    } else if (a == "--overlay" && has_value) {
      overlay_path = args[++i];
    } else if (a == "--lookup" && has_value) {
      const auto m = parse_lookup_method(args[++i]);
      if (!m) {
        std::fprintf(stderr, "handeye detect: --lookup: '%s' is not interpolate or plane\n",
                     args[i].c_str());
        return kExitInvalidInput;
      }
      method = *m;
    } else {
      std::fprintf(stderr, "handeye detect: unknown or incomplete argument '%s'\n%s", a.c_str(),
                   kUsage);
      return kExitInvalidInput;
    }
  }
  try {
    if (image_path.empty()) throw InputError("--image: required");
    if (depth_path.empty() != intrinsics_path.empty())
      throw InputError("--depth and --intrinsics: give both or neither");
    BoardSpec spec;
    if (!board_path.empty()) spec = read_board_spec(board_path, "--board");
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_UNCHANGED);
    if (image.empty()) throw InputError("--image: cannot read " + image_path);
    if (image.depth() != CV_8U) throw InputError("--image: must be an 8-bit image");
    std::optional<CameraModel> camera;
    cv::Mat cloud;
    if (!intrinsics_path.empty()) {
      camera = read_intrinsics(intrinsics_path, "--intrinsics");
      if (image.cols != camera->width || image.rows != camera->height)
        throw InputError("--image: size differs from intrinsics width/height");
      const cv::Mat depth = cv::imread(depth_path, cv::IMREAD_UNCHANGED);
      if (depth.empty()) throw InputError("--depth: cannot read " + depth_path);
      if (depth.type() != CV_16UC1) throw InputError("--depth: must be a 16-bit grey PNG in mm");
      cloud = cloud_from_depth(depth, *camera);
    }
    const BoardDetection d = detect_board(image, spec, {}, camera ? &*camera : nullptr);
    if (!overlay_path.empty()) draw_overlay(image, spec, d, overlay_path);
    if (!d.found) {
      std::fprintf(stderr, "handeye detect: %s\n", d.error.c_str());
      return kExitInvalidInput;
    }
    std::vector<PointLookup> points;
    if (camera) points = lookup_points(cloud, *camera, d, method);
    nlohmann::ordered_json circles = nlohmann::ordered_json::array();
    for (const DetectedCircle& c : d.circles) {
      nlohmann::ordered_json item = {{"index", c.index},
                                     {"u", c.center_px.x()},
                                     {"v", c.center_px.y()},
                                     {"diameter_px", c.diameter_px}};
      if (camera) {
        const PointLookup& p = points[c.index];
        if (p.point)
          item["camera"] = {p.point->x(), p.point->y(), p.point->z()};
        else
          item["camera_error"] = p.error;
      }
      circles.push_back(item);
    }
    nlohmann::ordered_json doc = {{"circles", circles}};
    if (camera) doc["lookup"] = std::string(to_string(method));
    doc["max_residual_px"] = d.max_residual_px;
    std::printf("%s\n", doc.dump(2).c_str());
    return kExitOk;
  } catch (const InputError& e) {
    std::fprintf(stderr, "handeye detect: %s\n", e.what());
    return kExitInvalidInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "handeye detect: %s\n", e.what());
    return kExitInvalidInput;
  }
}

const CommandRegistrar registrar({"detect", "ordered circle centres of one board image (JSON)",
                                  detect});

}  // namespace
}  // namespace handeye::cli
