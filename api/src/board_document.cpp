#include "handeye/api/board_document.hpp"

#include "document_reader.hpp"
#include "handeye/core/board_layout.hpp"

namespace handeye::api {

using detail::DocumentReader;
using detail::member_path;

Parsed<BoardSpec> parse_board_document(const Json& document, const std::string& path) {
  DocumentReader reader;
  Parsed<BoardSpec> out;
  BoardSpec spec;
  if (!reader.object(document, path,
                     {"rows", "cols", "spacing_mm", "circle_diameter_mm", "origin_diameter_mm",
                      "cross", "cross_line_width_mm", "margin_mm", "polarity", "page"})) {
    out.errors = reader.take_errors();
    return out;
  }
  auto integer = [&](std::string_view key, int& field) {
    if (const Json* v = DocumentReader::optional(document, key))
      if (auto i = reader.integer(*v, member_path(path, key))) field = *i;
  };
  auto number = [&](std::string_view key, double& field) {
    if (const Json* v = DocumentReader::optional(document, key))
      if (auto x = reader.number(*v, member_path(path, key))) field = *x;
  };
  integer("rows", spec.rows);
  integer("cols", spec.cols);
  number("spacing_mm", spec.spacing_mm);
  number("circle_diameter_mm", spec.circle_diameter_mm);
  number("origin_diameter_mm", spec.origin_diameter_mm);
  number("cross_line_width_mm", spec.cross_line_width_mm);
  number("margin_mm", spec.margin_mm);
  if (const Json* v = DocumentReader::optional(document, "cross"))
    if (auto b = reader.boolean(*v, member_path(path, "cross"))) spec.cross = *b;
  if (const Json* v = DocumentReader::optional(document, "polarity")) {
    if (auto s = reader.string(*v, member_path(path, "polarity"))) {
      if (auto p = parse_board_polarity(*s))
        spec.polarity = *p;
      else
        reader.error(
            member_path(path, "polarity"),
            "unknown polarity \"" + *s + "\" (known: \"dark-on-light\", \"light-on-dark\")");
    }
  }
  if (const Json* v = DocumentReader::optional(document, "page")) {
    if (auto s = reader.string(*v, member_path(path, "page"))) {
      try {
        parse_page_size(*s);
        spec.page = *s;
      } catch (const std::invalid_argument& e) {
        const std::string m = e.what();
        reader.error(member_path(path, "page"), m.substr(m.find(':') + 2));
      }
    }
  }
  if (!reader.failed()) {
    // validate() messages read "field: reason" (one "rows/cols: ..." names two fields).
    for (const std::string& m : spec.validate()) {
      const auto colon = m.find(':');
      const std::string field = colon == std::string::npos ? "" : m.substr(0, colon);
      const std::string reason = colon == std::string::npos ? m : m.substr(colon + 2);
      reader.error(field.empty() ? path : member_path(path, field), reason);
    }
  }
  out.errors = reader.take_errors();
  if (out.errors.empty()) out.value = spec;
  return out;
}

Parsed<BoardSpec> parse_board_document_text(std::string_view text) {
  return detail::parse_document_text(
      text, [](const Json& document) { return parse_board_document(document); });
}

Json board_document_to_json(const BoardSpec& b) {
  Json j;
  j["rows"] = b.rows;
  j["cols"] = b.cols;
  j["spacing_mm"] = b.spacing_mm;
  j["circle_diameter_mm"] = b.circle_diameter_mm;
  j["origin_diameter_mm"] = b.origin_diameter_mm;
  j["cross"] = b.cross;
  j["cross_line_width_mm"] = b.cross_line_width_mm;
  j["margin_mm"] = b.margin_mm;
  j["polarity"] = std::string(to_string(b.polarity));
  j["page"] = b.page;
  return j;
}

}  // namespace handeye::api
