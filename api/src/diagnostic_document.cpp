#include "handeye/api/diagnostic_document.hpp"

#include "document_reader.hpp"
#include "document_writer.hpp"

namespace handeye::api {

using detail::DocumentReader;
using detail::element_path;
using detail::member_path;

Json diagnostics_to_json(const std::vector<Diagnostic>& diagnostics) {
  return detail::tree([&](detail::TreeWriter& w) { detail::write_diagnostics(w, diagnostics); });
}

Parsed<std::vector<Diagnostic>> parse_diagnostics(const Json& value, const std::string& path) {
  Parsed<std::vector<Diagnostic>> out;
  DocumentReader reader;
  std::vector<Diagnostic> diagnostics;
  if (reader.array(value, path) != nullptr) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string p = element_path(path, i);
      const Json& item = value[i];
      if (!reader.object(item, p, {"severity", "code", "message", "field"})) continue;
      Diagnostic d;
      if (const Json* v = reader.required(item, p, "severity")) {
        if (std::optional<std::string> s = reader.string(*v, member_path(p, "severity"))) {
          if (*s == "info")
            d.severity = Severity::info;
          else if (*s == "warning")
            d.severity = Severity::warning;
          else if (*s == "error")
            d.severity = Severity::error;
          else
            reader.error(member_path(p, "severity"),
                         "must be \"info\", \"warning\" or \"error\", got \"" + *s + "\"");
        }
      }
      if (const Json* v = reader.required(item, p, "code"))
        d.code = reader.string(*v, member_path(p, "code")).value_or("");
      if (const Json* v = DocumentReader::optional(item, "message"))
        d.message = reader.string(*v, member_path(p, "message")).value_or("");
      if (const Json* v = DocumentReader::optional(item, "field"))
        d.field = reader.string(*v, member_path(p, "field")).value_or("");
      diagnostics.push_back(std::move(d));
    }
  }
  out.errors = reader.take_errors();
  if (out.errors.empty()) out.value = std::move(diagnostics);
  return out;
}

}  // namespace handeye::api
