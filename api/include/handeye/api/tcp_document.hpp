#pragma once
// The TCP document and its result document (docs/documents.md): the flange poses of >= 4
// touches of one fixed point, in declared units and rotation convention, and what
// solve_tcp returns.
#include <string>
#include <string_view>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/tcp_calibration.hpp"

namespace handeye::api {

struct TcpDocument {
  TcpProblem problem;
  TcpOptions options;       // the "solver" object; documented defaults where absent
  std::string description;  // optional free text
  Json truth;               // optional, kept verbatim, never read by the solver; null if absent
};

Parsed<TcpDocument> parse_tcp_document(const Json& document);
Parsed<TcpDocument> parse_tcp_document_text(std::string_view text);
Json tcp_document_to_json(const TcpDocument& document);

Json tcp_result_document_to_json(const TcpResult& result);
// Required: success, units, rotation, tcp_in_end, point_in_base; the rest optional.
Parsed<TcpResult> parse_tcp_result_document(const Json& document);
Parsed<TcpResult> parse_tcp_result_document_text(std::string_view text);

}  // namespace handeye::api
