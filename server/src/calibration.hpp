#pragma once
// A calibration resource: its pose format, board and solver options as created, and the problem
// document assembled from its stored captures and touch points (the one document format).
#include <nlohmann/json.hpp>
#include <string>

#include "handeye/api/json_text.hpp"
#include "handeye/core/board.hpp"
#include "handeye/core/pose.hpp"

namespace handeye::server {

class Store;

// Between the server's JSON values and the documents' ordered ones.
inline api::Json to_document(const nlohmann::json& value) {
  return api::Json::parse(value.dump());
}
inline nlohmann::json from_document(const api::Json& value) {
  return nlohmann::json::parse(value.dump());
}

// Validates a create body and returns the calibration document to store (id and created_at
// added). `default_board` is used when the body names none. Throws ApiError naming the field.
nlohmann::json make_calibration(const nlohmann::json& body, const BoardSpec& default_board);

PoseFormat calibration_format(const nlohmann::json& calibration);
BoardSpec calibration_board(const nlohmann::json& calibration);

// BoardSpec <-> JSON ({rows, cols, spacing_mm, ...}).
nlohmann::json board_to_json(const BoardSpec& spec);
BoardSpec board_from_json(const nlohmann::json& value, const std::string& path);

// {units, rotation, touch_points, captures, solver} of the stored data. `solver` replaces the
// calibration's solver options when not null.
api::Json assemble_problem(Store& store, const nlohmann::json& calibration,
                           const nlohmann::json& solver = nullptr);

// Fetches the calibration or throws ApiError 404 naming `id`.
nlohmann::json require_calibration(Store& store, const std::string& id);

}  // namespace handeye::server
