// The TCP document and its result document: parsing, errors at their paths, round trips.
#include <catch2/catch.hpp>

#include "handeye/api/tcp_document.hpp"
#include "sample_documents.hpp"

using namespace handeye;
using namespace handeye::api;
using handeye::test::sample_tcp_json;

namespace {

bool has_error_at(const std::vector<DocumentError>& errors, const std::string& field,
                  const std::string& text) {
  for (const DocumentError& e : errors)
    if (e.field == field && e.message.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("a valid TCP document parses, solves, and round-trips") {
  const Parsed<TcpDocument> parsed = parse_tcp_document(sample_tcp_json());
  INFO(format_errors(parsed.errors));
  REQUIRE(parsed.ok());
  CHECK(parsed.value->problem.poses.size() == 4);
  CHECK(parsed.value->problem.poses[3].id == "t4");
  CHECK(parsed.value->options.min_poses == TcpOptions{}.min_poses);
  const Json written = tcp_document_to_json(*parsed.value);
  const Parsed<TcpDocument> again = parse_tcp_document_text(to_pretty_text(written));
  REQUIRE(again.ok());
  CHECK(tcp_document_to_json(*again.value) == written);

  const TcpResult result = solve_tcp(parsed.value->options, parsed.value->problem);
  const Json result_json = tcp_result_document_to_json(result);
  const Parsed<TcpResult> back = parse_tcp_result_document_text(to_pretty_text(result_json));
  INFO(format_errors(back.errors));
  REQUIRE(back.ok());
  CHECK(back.value->success == result.success);
  CHECK(back.value->tcp_in_end == result.tcp_in_end);
  CHECK(back.value->point_in_base == result.point_in_base);
  CHECK(back.value->tcp_sigma == result.tcp_sigma);
  CHECK(back.value->rms_error == result.rms_error);
  CHECK(back.value->max_error == result.max_error);
  CHECK(back.value->min_singular_value == result.min_singular_value);
  CHECK(back.value->noise_gain == result.noise_gain);
  CHECK(back.value->rotation_spread_deg == result.rotation_spread_deg);
  REQUIRE(back.value->residuals.size() == result.residuals.size());
  CHECK(back.value->residuals[1].pose == result.residuals[1].pose);
  CHECK(back.value->residuals[1].residual == result.residuals[1].residual);
  CHECK(back.value->diagnostics.size() == result.diagnostics.size());
  CHECK(tcp_result_document_to_json(*back.value) == result_json);
}

TEST_CASE("TCP document mistakes are reported at their paths") {
  Json j = sample_tcp_json();
  j["poses"][2]["pose"][4] = "x";
  CHECK(has_error_at(parse_tcp_document(j).errors, "poses[2].pose[4]", "expected a number"));

  j = sample_tcp_json();
  j["poses"].erase(j["poses"].begin());
  CHECK(has_error_at(parse_tcp_document(j).errors, "poses", "at least 4"));

  j = sample_tcp_json();
  j["poses"][1]["id"] = "t1";
  CHECK(has_error_at(parse_tcp_document(j).errors, "poses[1].id", "used twice"));

  j = sample_tcp_json();
  j["solver"] = {{"min_poses", 2}};
  CHECK(has_error_at(parse_tcp_document(j).errors, "solver.min_poses", "at least 3"));

  j = sample_tcp_json();
  j["solver"] = {{"min_singular", 0.2}};
  CHECK(has_error_at(parse_tcp_document(j).errors, "solver.min_singular", "unknown key"));

  j = sample_tcp_json();
  j.erase("units");
  CHECK(has_error_at(parse_tcp_document(j).errors, "units", "required"));

  j = sample_tcp_json();
  j["poses"][0].erase("pose");
  CHECK(has_error_at(parse_tcp_document(j).errors, "poses[0].pose", "required"));
}
