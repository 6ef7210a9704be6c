#pragma once
// The inputs of the offline commands (detect, localize): whole files, JSON documents, camera
// intrinsics, comma-separated numbers. Every failure is an InputError naming the option and
// the reason; the commands print it and exit 2.
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/api/json_text.hpp"
#include "handeye/core/camera_model.hpp"

namespace handeye::cli {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string read_text(const std::string& path, const char* option);
// Strict JSON (api/json_text.hpp): syntax errors and repeated keys name their place.
api::Json read_json(const std::string& path, const char* option);
// The frame store's intrinsics.json: {"width", "height", "fx", "fy", "cx", "cy", optional
// "k1", "k2", "p1", "p2", "k3"} (api/localization_document.hpp).
CameraModel read_intrinsics(const std::string& path, const char* option);
// "1,2.5,-3" -> {1, 2.5, -3}.
std::vector<double> parse_number_list(const std::string& text, const char* option);

}  // namespace handeye::cli
