#pragma once
// The localization result document (docs/localization.md):
//   {"success", "units": {"length", "angle"}, "rotation", "detections",
//    "peaches": [{"id", "center_camera", "center_end", "center_base", "centroid_camera",
//                 "centroid_end", "centroid_base", "radius", "score", "box": [x, y, w, h],
//                 "points", "occluded", "visible_fraction", "fit": "silhouette"|"sphere",
//                 "fit_rms", "flags": [...], "grasp": {"point_end", "point_base",
//                 "approach_end", "approach_base"}}],
//    "camera_to_base": {pose in `rotation`} | null, "diagnostics": [...]}
// Points and radii in units.length; *_base fields null without a robot pose.
// And the intrinsics file of the CLI (the frame store's intrinsics.json): {"width", "height",
// "fx", "fy", "cx", "cy", optional "k1", "k2", "p1", "p2", "k3"}.
#include <optional>
#include <string_view>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/camera_model.hpp"
#include "handeye/core/peach_localization.hpp"
#include "handeye/core/pose.hpp"

namespace handeye::api {

// `camera_to_base` (mm), when the robot pose is known, is written as a pose in `format`.
Json localization_to_json(const PeachLocalization& localization, const PoseFormat& format,
                          const std::optional<Eigen::Isometry3d>& camera_to_base = std::nullopt);

Parsed<CameraModel> parse_intrinsics_document(const Json& document);

// camera_to_end of a hand-eye result document in millimetres (the document writes it in the
// problem's length unit). Errors name the field; an unsuccessful result is an error too.
Parsed<Eigen::Isometry3d> camera_to_end_from_result_document(const Json& document);

}  // namespace handeye::api
