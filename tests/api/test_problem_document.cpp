// The problem document: what a valid one gives, the round trip, and that every kind of mistake
// is reported at the right JSON path with a message saying why.
#include <catch2/catch.hpp>
#include <string>

#include "handeye/api/problem_document.hpp"
#include "handeye/api/solver_options_document.hpp"
#include "sample_documents.hpp"

using namespace handeye;
using namespace handeye::api;
using handeye::test::sample_problem_json;

namespace {

std::string all_errors(const std::vector<DocumentError>& errors) {
  return format_errors(errors);
}

// True when some error names exactly `field` and its message contains `text`.
bool has_error_at(const std::vector<DocumentError>& errors, const std::string& field,
                  const std::string& text) {
  for (const DocumentError& e : errors)
    if (e.field == field && e.message.find(text) != std::string::npos) return true;
  return false;
}

Parsed<ProblemDocument> parse(const Json& j) {
  return parse_problem_document(j);
}

}  // namespace

TEST_CASE("a valid problem document gives its values and the documented defaults") {
  const Parsed<ProblemDocument> parsed = parse(sample_problem_json());
  INFO(all_errors(parsed.errors));
  REQUIRE(parsed.ok());
  const HandEyeProblem& p = parsed.value->problem;
  CHECK(p.format.units.length == LengthUnit::millimetre);
  CHECK(p.format.units.angle == AngleUnit::degree);
  CHECK(p.format.rotation == RotationConvention::rz_ry_rx);
  REQUIRE(p.touch_points.size() == 4);
  CHECK(p.touch_points[2].index == 15);
  CHECK(p.touch_points[2].base == Eigen::Vector3d(450.0, -100.0, 20.0));
  REQUIRE(p.captures.size() == 3);
  CHECK(p.captures[1].id == "c02");
  CHECK(p.captures[1].pose == std::vector<double>{520.0, 10.0, 410.0, 175.0, 5.0, 88.0});
  REQUIRE(p.captures[1].points.size() == 3);
  CHECK(p.captures[1].points[2].index == 15);
  CHECK(p.captures[1].points[2].camera == Eigen::Vector3d(-98.0, 93.0, 379.0));
  // Fields the sample leaves out keep SolverOptions' defaults.
  const SolverOptions defaults;
  const SolverOptions& o = parsed.value->options;
  CHECK(o.method == SolverMethod::robust);
  CHECK(o.tolerance == defaults.tolerance);
  CHECK(o.screening_alpha == defaults.screening_alpha);
  CHECK(o.min_inlier_touch_points == defaults.min_inlier_touch_points);
  CHECK(o.lm_loss == defaults.lm_loss);
  CHECK(o.check_conventions == defaults.check_conventions);
  CHECK_FALSE(o.weight.has_value());
  CHECK(parsed.value->truth.is_null());
}

TEST_CASE("the solver object may be omitted") {
  Json j = sample_problem_json();
  j.erase("solver");
  const Parsed<ProblemDocument> parsed = parse(j);
  REQUIRE(parsed.ok());
  CHECK(parsed.value->options.max_iterations == SolverOptions{}.max_iterations);
}

TEST_CASE("writing a problem document and parsing it back gives the same problem") {
  Json j = sample_problem_json();
  j["solver"] = {{"method", "lm"},
                 {"max_iterations", 17},
                 {"tolerance", 1e-7},
                 {"weight", {{"function", "igg3"}, {"k0", 1.2}, {"k1", 3.5}}},
                 {"screening_alpha", 0.001},
                 {"min_inlier_touch_points", 4},
                 {"lm_loss", "cauchy"},
                 {"lm_loss_scale", 0.8},
                 {"check_conventions", false}};
  j["truth"] = {{"camera_to_end", {{"translation", {1, 2, 3}}}}};
  j["description"] = "bench test";
  const Parsed<ProblemDocument> first = parse(j);
  INFO(all_errors(first.errors));
  REQUIRE(first.ok());
  const Json written = problem_document_to_json(*first.value);
  const Parsed<ProblemDocument> second = parse(written);
  INFO(all_errors(second.errors));
  REQUIRE(second.ok());
  CHECK(problem_document_to_json(*second.value) == written);
  const SolverOptions& o = second.value->options;
  CHECK(o.method == SolverMethod::lm);
  CHECK(o.max_iterations == 17);
  CHECK(o.tolerance == 1e-7);
  REQUIRE(o.weight.has_value());
  CHECK(o.weight->kind == WeightKind::igg3);
  CHECK(o.weight->k0 == 1.2);
  CHECK(o.weight->k1 == 3.5);
  CHECK(o.screening_alpha == 0.001);
  CHECK(o.min_inlier_touch_points == 4);
  CHECK(o.lm_loss == LmLoss::cauchy);
  CHECK(o.lm_loss_scale == 0.8);
  CHECK_FALSE(o.check_conventions);
  CHECK(second.value->truth == j["truth"]);
  CHECK(second.value->description == "bench test");
  // The values written are the values read, untouched by unit conversion.
  CHECK(written["captures"][2]["pose"] == j["captures"][2]["pose"]);
  CHECK(written["touch_points"] == j["touch_points"]);
}

TEST_CASE("every method name parses and is written back under the same name") {
  for (SolverMethod m : kAllSolverMethods) {
    Json j = sample_problem_json();
    j["solver"] = {{"method", std::string(to_string(m))}};
    const Parsed<ProblemDocument> parsed = parse(j);
    REQUIRE(parsed.ok());
    CHECK(parsed.value->options.method == m);
    CHECK(solver_options_to_json(parsed.value->options)["method"] == to_string(m));
  }
}

TEST_CASE("units and rotation are required, never guessed") {
  Json j = sample_problem_json();
  j.erase("units");
  j.erase("rotation");
  const Parsed<ProblemDocument> parsed = parse(j);
  REQUIRE_FALSE(parsed.ok());
  CHECK(has_error_at(parsed.errors, "units", "required"));
  CHECK(has_error_at(parsed.errors, "rotation", "required"));

  j = sample_problem_json();
  j["units"].erase("angle");
  CHECK(has_error_at(parse(j).errors, "units.angle", "required"));

  j = sample_problem_json();
  j["units"]["length"] = "cm";
  CHECK(has_error_at(parse(j).errors, "units.length", "\"cm\""));

  j = sample_problem_json();
  j["rotation"] = "XYZ";
  CHECK(has_error_at(parse(j).errors, "rotation", "unknown rotation convention \"XYZ\""));
}

TEST_CASE("a wrong type is reported at its full path") {
  Json j = sample_problem_json();
  j["captures"][2]["points"][0]["camera"][1] = "12.5";
  Parsed<ProblemDocument> parsed = parse(j);
  REQUIRE_FALSE(parsed.ok());
  CHECK(has_error_at(parsed.errors, "captures[2].points[0].camera[1]",
                     "expected a number, got a string"));

  j = sample_problem_json();
  j["touch_points"][1]["index"] = 4.5;
  CHECK(has_error_at(parse(j).errors, "touch_points[1].index", "expected an integer"));

  j = sample_problem_json();
  j["captures"] = Json::object();
  CHECK(has_error_at(parse(j).errors, "captures", "expected an array, got an object"));

  j = sample_problem_json();
  j["solver"]["check_conventions"] = "yes";
  CHECK(has_error_at(parse(j).errors, "solver.check_conventions", "expected true or false"));

  CHECK(has_error_at(parse(Json::array()).errors, "", "expected an object, got an array"));
}

TEST_CASE("unknown keys are errors naming the key, so typos are never ignored") {
  Json j = sample_problem_json();
  j["captures"][0]["poses"] = j["captures"][0]["pose"];
  j["solver"]["max_iteration"] = 10;
  j["touch_point"] = Json::array();
  const Parsed<ProblemDocument> parsed = parse(j);
  REQUIRE_FALSE(parsed.ok());
  CHECK(has_error_at(parsed.errors, "captures[0].poses", "unknown key \"poses\""));
  CHECK(has_error_at(parsed.errors, "solver.max_iteration", "unknown key \"max_iteration\""));
  CHECK(has_error_at(parsed.errors, "touch_point", "unknown key"));
  // Every mistake of the document is reported at once, not just the first.
  CHECK(parsed.errors.size() == 3);
}

TEST_CASE("a key repeated in one object is an error at its path") {
  const std::string text = R"({"units": {"length": "mm", "angle": "deg"}, "rotation": "Rz*Ry*Rx",
    "touch_points": [{"index": 0, "base": [1, 2, 3]}],
    "captures": [{"id": "a", "pose": [0, 0, 0, 0, 0, 0], "pose": [1, 0, 0, 0, 0, 0],
                  "points": [{"index": 0, "camera": [1, 2, 3]}]}]})";
  const Parsed<ProblemDocument> parsed = parse_problem_document_text(text);
  REQUIRE_FALSE(parsed.ok());
  CHECK(has_error_at(parsed.errors, "captures[0].pose", "more than once"));
}

TEST_CASE("invalid JSON names the line and column") {
  const Parsed<ProblemDocument> parsed =
      parse_problem_document_text("{\n  \"units\": {\"length\": \"mm\",}\n}");
  REQUIRE_FALSE(parsed.ok());
  REQUIRE(parsed.errors.size() == 1);
  CHECK(parsed.errors[0].field.empty());
  CHECK(parsed.errors[0].message.find("invalid JSON") != std::string::npos);
  CHECK(parsed.errors[0].message.find("line 2") != std::string::npos);
  CHECK_FALSE(parse_problem_document_text("").ok());
  CHECK_FALSE(parse_problem_document_text(std::string(200, '[')).ok());
}

TEST_CASE("numbers must be finite") {
  // JSON has no NaN; an overflowing literal reads as infinity.
  std::string text = sample_problem_json().dump();
  text.replace(text.find("600.0"), 5, "1e999");
  const Parsed<ProblemDocument> parsed = parse_problem_document_text(text);
  REQUIRE_FALSE(parsed.ok());
  CHECK(has_error_at(parsed.errors, "touch_points[0].base[0]", "must be finite"));

  Json j = sample_problem_json();
  j["captures"][1]["pose"][4] = std::numeric_limits<double>::quiet_NaN();
  CHECK(has_error_at(parse(j).errors, "captures[1].pose[4]", "must be finite"));
}

TEST_CASE("poses are checked against the declared convention and angle unit") {
  Json j = sample_problem_json();
  j["captures"][0]["pose"].push_back(1.0);
  CHECK(has_error_at(parse(j).errors, "captures[0].pose", "expected 6 numbers"));

  j = sample_problem_json();
  j["units"]["angle"] = "rad";  // the sample's 180° angles cannot be radians
  CHECK(has_error_at(parse(j).errors, "captures[0].pose[3]", "are these degrees?"));

  j = sample_problem_json();
  j["rotation"] = "quaternion";
  j["captures"][0]["pose"] = {500.0, 0.0, 400.0, 0.0, 1.0, 0.0, 0.0};
  j["captures"][1]["pose"] = {500.0, 0.0, 400.0, 1.0, 1.0, 0.0, 0.0};
  j["captures"][2]["pose"] = {500.0, 0.0, 400.0, 0.0, 1.0, 0.0};
  const Parsed<ProblemDocument> quaternion = parse(j);
  CHECK_FALSE(has_error_at(quaternion.errors, "captures[0].pose", ""));
  CHECK(has_error_at(quaternion.errors, "captures[1].pose", "unit length"));
  CHECK(has_error_at(quaternion.errors, "captures[2].pose", "expected 7 numbers"));

  j = sample_problem_json();
  j["rotation"] = "rotvec";
  for (auto& c : j["captures"]) c["pose"] = {500.0, 0.0, 400.0, 3.1, 0.0, 0.0};
  CHECK(has_error_at(parse(j).errors, "units.angle", "always in radians"));
  j["units"]["angle"] = "rad";
  CHECK(parse(j).ok());
}

TEST_CASE("indices and ids must be consistent") {
  Json j = sample_problem_json();
  j["captures"][1]["points"][0]["index"] = 7;
  CHECK(has_error_at(parse(j).errors, "captures[1].points[0].index",
                     "no touch point has index 7 (touch_points lists 0, 4, 15, 19)"));

  j = sample_problem_json();
  j["touch_points"][3]["index"] = 0;
  CHECK(has_error_at(parse(j).errors, "touch_points[3].index",
                     "listed twice (also touch_points[0])"));

  j = sample_problem_json();
  j["captures"][2]["id"] = "c01";
  CHECK(has_error_at(parse(j).errors, "captures[2].id", "used twice"));

  j = sample_problem_json();
  j["captures"][0]["points"][1]["index"] = 0;
  CHECK(has_error_at(parse(j).errors, "captures[0].points[1].index", "listed twice"));

  j = sample_problem_json();
  j["captures"][0]["points"] = Json::array();
  CHECK(has_error_at(parse(j).errors, "captures[0].points", "at least one point"));

  j = sample_problem_json();
  j["touch_points"][0]["index"] = -1;
  CHECK(has_error_at(parse(j).errors, "touch_points[0].index", "negative"));
}

TEST_CASE("solver options are range-checked field by field") {
  auto errors_for = [](const Json& solver) {
    Json j = sample_problem_json();
    j["solver"] = solver;
    return parse(j).errors;
  };
  CHECK(has_error_at(errors_for({{"method", "ransac"}}), "solver.method",
                     "unknown method \"ransac\"; one of \"svd\""));
  CHECK(has_error_at(errors_for({{"max_iterations", 0}}), "solver.max_iterations", "between"));
  CHECK(has_error_at(errors_for({{"tolerance", -1}}), "solver.tolerance", "negative"));
  CHECK(has_error_at(errors_for({{"screening_alpha", 1.5}}), "solver.screening_alpha",
                     "probability"));
  CHECK(has_error_at(errors_for({{"min_inlier_touch_points", 0}}), "solver.min_inlier_touch_points",
                     "at least 1"));
  CHECK(has_error_at(errors_for({{"lm_loss", "l2"}}), "solver.lm_loss", "unknown loss"));
  CHECK(has_error_at(errors_for({{"lm_loss_scale", -0.1}}), "solver.lm_loss_scale", "negative"));
  CHECK(
      has_error_at(errors_for({{"weight", {{"k0", 2.0}}}}), "solver.weight.function", "required"));
  CHECK(has_error_at(errors_for({{"weight", {{"function", "danish"}, {"k1", 3.0}}}}),
                     "solver.weight.k1", "only"));
  CHECK(has_error_at(errors_for({{"weight", {{"function", "igg1"}, {"k0", 3.0}, {"k1", 2.0}}}}),
                     "solver.weight.k1", "greater than k0"));
  CHECK(has_error_at(errors_for({{"weight", {{"function", "danish"}, {"k0", 0}}}}),
                     "solver.weight.k0", "greater than 0"));
  CHECK(has_error_at(errors_for({{"weight", {{"function", "bisquare"}}}}), "solver.weight.function",
                     "unknown weight function"));

  // A weight function without constants takes its documented standard ones.
  Json j = sample_problem_json();
  j["solver"] = {{"weight", {{"function", "huber"}}}};
  const Parsed<ProblemDocument> parsed = parse(j);
  REQUIRE(parsed.ok());
  REQUIRE(parsed.value->options.weight.has_value());
  CHECK(parsed.value->options.weight->k0 == WeightFunction::standard(WeightKind::huber).k0);
  // null means "the method's own weight function".
  j["solver"] = {{"weight", nullptr}};
  REQUIRE(parse(j).ok());
  CHECK_FALSE(parse(j).value->options.weight.has_value());
}

TEST_CASE("truth must be an object when present, and is otherwise ignored") {
  Json j = sample_problem_json();
  j["truth"] = 3;
  CHECK(has_error_at(parse(j).errors, "truth", "expected an object"));
  j["truth"] = {{"anything", {1, 2, 3}}, {"nested", {{"deep", true}}}};
  REQUIRE(parse(j).ok());
}

TEST_CASE("the stated noise: touch sigma and point covariance are read, written and checked") {
  Json j = sample_problem_json();
  j["touch_points"][0]["sigma"] = 0.3;
  j["captures"][1]["points"][0]["covariance"] = {0.04, 0.01, 0.0, 0.01, 0.05, 0.0, 0.0, 0.0, 0.5};
  j["solver"]["joint_refinement"] = false;
  const Parsed<ProblemDocument> parsed = parse(j);
  INFO(all_errors(parsed.errors));
  REQUIRE(parsed.ok());
  const HandEyeProblem& p = parsed.value->problem;
  REQUIRE(p.touch_points[0].sigma);
  CHECK(*p.touch_points[0].sigma == 0.3);
  CHECK_FALSE(p.touch_points[1].sigma);
  REQUIRE(p.captures[1].points[0].covariance);
  // Row-major: element 1 is (0, 1), element 8 is (2, 2).
  CHECK((*p.captures[1].points[0].covariance)(0, 1) == 0.01);
  CHECK((*p.captures[1].points[0].covariance)(2, 2) == 0.5);
  CHECK_FALSE(p.captures[1].points[1].covariance);
  CHECK_FALSE(parsed.value->options.joint_refinement);
  const Json written = problem_document_to_json(*parsed.value);
  CHECK(written["touch_points"][0]["sigma"] == 0.3);
  CHECK_FALSE(written["touch_points"][1].contains("sigma"));
  CHECK(written["captures"][1]["points"][0]["covariance"] ==
        j["captures"][1]["points"][0]["covariance"]);
  CHECK(written["solver"]["joint_refinement"] == false);

  const std::string at = "captures[1].points[0].covariance";
  j = sample_problem_json();
  j["captures"][1]["points"][0]["covariance"] = {1, 0, 0, 0, 1, 0, 0, 0};
  CHECK(has_error_at(parse(j).errors, at, "expected 9 numbers, got 8"));
  j["captures"][1]["points"][0]["covariance"] = {1, 0.5, 0, 0, 1, 0, 0, 0, 1};
  CHECK(has_error_at(parse(j).errors, at, "must be symmetric"));
  j["captures"][1]["points"][0]["covariance"] = {1, 0, 0, 0, -1, 0, 0, 0, 1};
  CHECK(has_error_at(parse(j).errors, at, "must be positive definite"));
  j["captures"][1]["points"][0]["covariance"] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  CHECK(has_error_at(parse(j).errors, at, "must be positive definite"));
  j["captures"][1]["points"][0]["covariance"] = {1, 0, 0, 0, "1", 0, 0, 0, 1};
  CHECK(has_error_at(parse(j).errors, at + "[4]", "expected a number, got a string"));
  j = sample_problem_json();
  j["touch_points"][2]["sigma"] = 0.0;
  CHECK(has_error_at(parse(j).errors, "touch_points[2].sigma", "must be greater than 0"));
  j["touch_points"][2]["sigma"] = "0.3";
  CHECK(has_error_at(parse(j).errors, "touch_points[2].sigma", "expected a number"));
  j = sample_problem_json();
  j["solver"]["joint_refinement"] = 1;
  CHECK(has_error_at(parse(j).errors, "solver.joint_refinement", "expected true or false"));
}

TEST_CASE("a capture point is written in another length unit with its covariance in its square") {
  // The daemon's lookups are in millimetres and its captures are stored in the calibration's
  // unit: metres here. 0.5 mm² is 5e-7 m².
  CapturePoint p;
  p.index = 7;
  p.camera = Eigen::Vector3d(12.5, -40.0, 612.0);
  Eigen::Matrix3d covariance;
  covariance << 0.04, 0.01, 0.0, 0.01, 0.05, 0.002, 0.0, 0.002, 0.5;
  p.covariance = covariance;
  const Json metres = capture_point_to_json(p, 0.001);
  CHECK(metres["index"] == 7);
  REQUIRE(metres["camera"].size() == 3);
  CHECK(metres["camera"][0].get<double>() == Approx(0.0125).epsilon(1e-15));
  CHECK(metres["camera"][2].get<double>() == Approx(0.612).epsilon(1e-15));
  REQUIRE(metres["covariance"].size() == 9);
  CHECK(metres["covariance"][1].get<double>() == Approx(1e-8).epsilon(1e-15));  // (0, 1)
  CHECK(metres["covariance"][5].get<double>() == Approx(2e-9).epsilon(1e-15));  // (1, 2)
  CHECK(metres["covariance"][8].get<double>() == Approx(5e-7).epsilon(1e-15));  // (2, 2)
  // Unscaled, and without a covariance, nothing is added or changed.
  const Json same = capture_point_to_json(p);
  CHECK(same["camera"] == Json::array({12.5, -40.0, 612.0}));
  CHECK(same["covariance"][4] == 0.05);
  p.covariance.reset();
  CHECK_FALSE(capture_point_to_json(p).contains("covariance"));
}
