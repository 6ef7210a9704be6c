#pragma once
// The result document (docs/documents.md): every field of HandEyeResult, lengths in the
// problem's length unit, `camera_to_end.rotation` in the problem's rotation convention and angle
// unit. Parsing it back gives the same HandEyeResult (the store and `handeye localize` need
// camera_to_end from it).
#include <string>
#include <string_view>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/hand_eye_result.hpp"

namespace handeye::api {

Json result_document_to_json(const HandEyeResult& result);
// The same document as compact text (byte for byte result_document_to_json(result).dump()),
// written straight from the result without building the tree: the daemon's answer.
std::string result_document_text(const HandEyeResult& result);

// Required: success, method, units, rotation, camera_to_end.matrix; everything else optional
// (absent = the HandEyeResult default). The matrix must be rigid; translation, rotation and
// quaternion_wxyz, when present, must agree with it.
Parsed<HandEyeResult> parse_result_document(const Json& document);
Parsed<HandEyeResult> parse_result_document_text(std::string_view text);

// A 4x4 rigid transform as the documents write it: rows of 4 numbers, as given (no unit
// conversion).
Json transform_matrix_to_json(const Eigen::Isometry3d& transform);
// {matrix, translation, rotation (in format's convention and angle unit), quaternion_wxyz}, the
// form of the result's camera_to_end; the translation is written as given.
Json transform_to_json(const Eigen::Isometry3d& transform, const PoseFormat& format);

}  // namespace handeye::api
