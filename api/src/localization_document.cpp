#include "handeye/api/localization_document.hpp"

#include <cmath>

#include "handeye/api/diagnostic_document.hpp"
#include "handeye/api/result_document.hpp"

namespace handeye::api {
namespace {

Json point(const Eigen::Vector3d& p_mm, double scale) {
  return Json::array({p_mm.x() * scale, p_mm.y() * scale, p_mm.z() * scale});
}
Json optional_point(const std::optional<Eigen::Vector3d>& p_mm, double scale) {
  return p_mm ? point(*p_mm, scale) : Json(nullptr);
}
Json direction(const Eigen::Vector3d& d) {
  return Json::array({d.x(), d.y(), d.z()});
}

}  // namespace

Json localization_to_json(const PeachLocalization& localization, const PoseFormat& format,
                          const std::optional<Eigen::Isometry3d>& camera_to_base) {
  const double scale = 1.0 / millimetres_per(format.units.length);
  Json peaches = Json::array();
  for (const LocalizedPeach& p : localization.peaches) {
    Json flags = Json::array();
    for (const std::string& f : p.flags) flags.push_back(f);
    peaches.push_back(Json{
        {"id", p.id},
        {"center_camera", point(p.center_camera, scale)},
        {"center_end", point(p.center_end, scale)},
        {"center_base", optional_point(p.center_base, scale)},
        {"centroid_camera", point(p.centroid_camera, scale)},
        {"centroid_end", point(p.centroid_end, scale)},
        {"centroid_base", optional_point(p.centroid_base, scale)},
        {"radius", p.radius * scale},
        {"score", p.score},
        {"box", Json::array({p.box.x, p.box.y, p.box.width, p.box.height})},
        {"points", p.points},
        {"occluded", p.occluded},
        {"visible_fraction", p.visible_fraction},
        {"fit", p.silhouette_fit ? "silhouette" : "sphere"},
        {"fit_rms", p.fit_rms * scale},
        {"flags", std::move(flags)},
        {"grasp",
         Json{{"point_end", point(p.center_end, scale)},
              {"point_base", optional_point(p.center_base, scale)},
              {"approach_end", direction(p.approach_end)},
              {"approach_base", p.approach_base ? direction(*p.approach_base) : Json(nullptr)}}},
    });
  }
  Json pose = nullptr;
  if (camera_to_base) {
    pose = Json::array();
    for (double v : transform_to_pose(*camera_to_base, format)) pose.push_back(v);
  }
  return Json{{"success", localization.success},
              {"units", Json{{"length", std::string(to_string(format.units.length))},
                             {"angle", std::string(to_string(format.units.angle))}}},
              {"rotation", std::string(to_string(format.rotation))},
              {"detections", localization.detections},
              {"peaches", std::move(peaches)},
              {"camera_to_base", std::move(pose)},
              {"diagnostics", diagnostics_to_json(localization.diagnostics)}};
}

Parsed<CameraModel> parse_intrinsics_document(const Json& document) {
  Parsed<CameraModel> out;
  if (!document.is_object()) {
    out.errors.push_back({"", "intrinsics: expected a JSON object"});
    return out;
  }
  static const char* known[] = {"width", "height", "fx", "fy", "cx", "cy",
                                "k1",    "k2",     "p1", "p2", "k3"};
  for (const auto& [key, value] : document.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok)
      out.errors.push_back({key,
                            "unknown field (expected width, height, fx, fy, cx, cy, "
                            "k1, k2, p1, p2, k3)"});
  }
  CameraModel cam;
  auto number = [&](const char* key, double& field, bool required) {
    const auto it = document.find(key);
    if (it == document.end()) {
      if (required) out.errors.push_back({key, "required, but missing"});
      return;
    }
    if (!it->is_number() || !std::isfinite(it->get<double>())) {
      out.errors.push_back({key, "must be a finite number"});
      return;
    }
    field = it->get<double>();
  };
  double width = 0, height = 0;
  number("width", width, true);
  number("height", height, true);
  number("fx", cam.fx, true);
  number("fy", cam.fy, true);
  number("cx", cam.cx, true);
  number("cy", cam.cy, true);
  number("k1", cam.k1, false);
  number("k2", cam.k2, false);
  number("p1", cam.p1, false);
  number("p2", cam.p2, false);
  number("k3", cam.k3, false);
  if (document.contains("width") && (width < 1 || width != std::floor(width)))
    out.errors.push_back({"width", "must be a positive whole number of pixels"});
  if (document.contains("height") && (height < 1 || height != std::floor(height)))
    out.errors.push_back({"height", "must be a positive whole number of pixels"});
  if (document.contains("fx") && !(cam.fx > 0)) out.errors.push_back({"fx", "must be positive"});
  if (document.contains("fy") && !(cam.fy > 0)) out.errors.push_back({"fy", "must be positive"});
  cam.width = static_cast<int>(width);
  cam.height = static_cast<int>(height);
  if (out.errors.empty()) out.value = cam;
  return out;
}

Parsed<Eigen::Isometry3d> camera_to_end_from_result_document(const Json& document) {
  Parsed<Eigen::Isometry3d> out;
  Parsed<HandEyeResult> result = parse_result_document(document);
  if (!result.ok()) {
    out.errors = std::move(result.errors);
    return out;
  }
  if (!result.value->success) {
    out.errors.push_back({"success",
                          "the hand-eye result is a failed solve: it has no "
                          "calibration to use (see its diagnostics)"});
    return out;
  }
  Eigen::Isometry3d t = result.value->camera_to_end;
  t.translation() *= millimetres_per(result.value->format.units.length);
  out.value = t;
  return out;
}

}  // namespace handeye::api
