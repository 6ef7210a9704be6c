#pragma once
// The board document: a BoardSpec as JSON (docs/vision.md), on its own (`handeye board --spec`,
// `handeye detect --board`) or embedded in the daemon's configuration. Every field is optional
// with the BoardSpec default; unknown keys, wrong types and invalid values are errors naming the
// field ("board.spacing_mm").
//
//   {"rows": 4, "cols": 5, "spacing_mm": 50, "circle_diameter_mm": 25,
//    "origin_diameter_mm": 40, "cross": true, "cross_line_width_mm": 1, "margin_mm": 10,
//    "polarity": "dark-on-light", "page": "A4"}
#include <string>
#include <string_view>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/board.hpp"

namespace handeye::api {

// `path` prefixes every error's field, e.g. "board" inside the configuration.
Parsed<BoardSpec> parse_board_document(const Json& document, const std::string& path = "");
Parsed<BoardSpec> parse_board_document_text(std::string_view text);
Json board_document_to_json(const BoardSpec& board);

}  // namespace handeye::api
