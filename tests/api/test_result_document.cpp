// The result document: every HandEyeResult field is written, and parsing the document gives the
// same result back; camera_to_end's redundant forms agree with independent constructions.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "handeye/api/result_document.hpp"

using namespace handeye;
using namespace handeye::api;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Isometry3d some_transform(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(2.5 * std::abs(u(rng)) + 0.1,
                                 Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(40 * u(rng), 60 * u(rng), 120 * u(rng));
  return t;
}

// A result with every field away from its default.
HandEyeResult full_result(std::mt19937& rng, PoseFormat format) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  HandEyeResult r;
  r.success = true;
  r.method = SolverMethod::danish_svd;
  r.format = format;
  r.camera_to_end = some_transform(rng);
  r.iterations = 7;
  r.converged = true;
  r.mean_abs_error = u(rng);
  r.rms_error = u(rng);
  r.axis_errors.x = {u(rng), u(rng), u(rng)};
  r.axis_errors.y = {u(rng), u(rng), u(rng)};
  r.axis_errors.z = {u(rng), u(rng), u(rng)};
  for (int c = 0; c < 3; ++c) {
    const std::string id = "c0" + std::to_string(c + 1);
    for (int i : {0, 4, 15, 19}) {
      PointResidual p;
      p.capture = id;
      p.index = i;
      p.residual = Eigen::Vector3d(u(rng), -u(rng), u(rng));
      p.error = p.residual.norm();
      p.weight = u(rng);
      r.points.push_back(p);
    }
    r.captures.push_back({id, u(rng)});
  }
  r.suspect_touch_points = {15, 4};
  r.uncertainty.available = true;
  r.uncertainty.translation = Eigen::Vector3d(u(rng), u(rng), u(rng));
  r.uncertainty.rotation_deg = Eigen::Vector3d(u(rng), u(rng), u(rng));
  r.uncertainty.translation_norm = u(rng);
  r.uncertainty.rotation_norm_deg = u(rng);
  r.diagnostics = {
      {Severity::warning, "suspect_touch_point", "touch point 15 is off", "touch_points[2]"},
      {Severity::info, "converged", "done", ""}};
  return r;
}

void check_equal(const HandEyeResult& a, const HandEyeResult& b) {
  CHECK(a.success == b.success);
  CHECK(a.method == b.method);
  CHECK(a.format.rotation == b.format.rotation);
  CHECK(a.format.units.length == b.format.units.length);
  CHECK(a.format.units.angle == b.format.units.angle);
  CHECK(a.camera_to_end.matrix() == b.camera_to_end.matrix());
  CHECK(a.iterations == b.iterations);
  CHECK(a.converged == b.converged);
  CHECK(a.mean_abs_error == b.mean_abs_error);
  CHECK(a.rms_error == b.rms_error);
  for (auto [x, y] : {std::pair{a.axis_errors.x, b.axis_errors.x},
                      {a.axis_errors.y, b.axis_errors.y},
                      {a.axis_errors.z, b.axis_errors.z}}) {
    CHECK(x.max == y.max);
    CHECK(x.min == y.min);
    CHECK(x.mean == y.mean);
  }
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    CHECK(a.points[i].capture == b.points[i].capture);
    CHECK(a.points[i].index == b.points[i].index);
    CHECK(a.points[i].residual == b.points[i].residual);
    CHECK(a.points[i].error == b.points[i].error);
    CHECK(a.points[i].weight == b.points[i].weight);
  }
  REQUIRE(a.captures.size() == b.captures.size());
  for (std::size_t i = 0; i < a.captures.size(); ++i) {
    CHECK(a.captures[i].capture == b.captures[i].capture);
    CHECK(a.captures[i].mean_abs_error == b.captures[i].mean_abs_error);
  }
  CHECK(a.suspect_touch_points == b.suspect_touch_points);
  CHECK(a.uncertainty.available == b.uncertainty.available);
  CHECK(a.uncertainty.translation == b.uncertainty.translation);
  CHECK(a.uncertainty.rotation_deg == b.uncertainty.rotation_deg);
  CHECK(a.uncertainty.translation_norm == b.uncertainty.translation_norm);
  CHECK(a.uncertainty.rotation_norm_deg == b.uncertainty.rotation_norm_deg);
  REQUIRE(a.diagnostics.size() == b.diagnostics.size());
  for (std::size_t i = 0; i < a.diagnostics.size(); ++i) {
    CHECK(a.diagnostics[i].severity == b.diagnostics[i].severity);
    CHECK(a.diagnostics[i].code == b.diagnostics[i].code);
    CHECK(a.diagnostics[i].message == b.diagnostics[i].message);
    CHECK(a.diagnostics[i].field == b.diagnostics[i].field);
  }
}

}  // namespace

TEST_CASE("a result document parses back to the same result, in every convention and unit") {
  std::mt19937 rng(11);
  for (RotationConvention c : kAllRotationConventions) {
    for (LengthUnit length : {LengthUnit::millimetre, LengthUnit::metre}) {
      for (AngleUnit angle : {AngleUnit::degree, AngleUnit::radian}) {
        // rotvec is always radians: a document cannot declare it in degrees.
        if (c == RotationConvention::rotvec && angle == AngleUnit::degree) continue;
        INFO(to_string(c) << " " << to_string(length) << " " << to_string(angle));
        const HandEyeResult original = full_result(rng, {c, {length, angle}});
        const Json written = result_document_to_json(original);
        // Through text, as the store and the CLI pass it.
        const Parsed<HandEyeResult> parsed = parse_result_document_text(to_pretty_text(written));
        INFO(format_errors(parsed.errors));
        REQUIRE(parsed.ok());
        check_equal(original, *parsed.value);
      }
    }
  }
}

TEST_CASE("camera_to_end is written as matrix, translation, rotation and quaternion that agree") {
  std::mt19937 rng(5);
  HandEyeResult r = full_result(rng, {RotationConvention::rz_ry_rx, {}});
  // Known angles: R = Rz(30°)·Ry(-20°)·Rx(10°), built with Eigen, not our conventions code.
  r.camera_to_end.linear() = (Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(-20 * kDeg, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  r.camera_to_end.translation() = Eigen::Vector3d(32.5, -41.0, 87.25);
  const Json j = result_document_to_json(r);
  const Json& t = j["camera_to_end"];
  CHECK(t["translation"] == Json::array({32.5, -41.0, 87.25}));
  for (int row = 0; row < 3; ++row) CHECK(t["matrix"][row][3] == t["translation"][row]);
  CHECK(t["matrix"][3] == Json::array({0.0, 0.0, 0.0, 1.0}));
  REQUIRE(t["rotation"].size() == 3);
  CHECK(t["rotation"][0].get<double>() == Approx(10.0).margin(1e-9));
  CHECK(t["rotation"][1].get<double>() == Approx(-20.0).margin(1e-9));
  CHECK(t["rotation"][2].get<double>() == Approx(30.0).margin(1e-9));
  const Eigen::Quaterniond q(
      t["quaternion_wxyz"][0].get<double>(), t["quaternion_wxyz"][1].get<double>(),
      t["quaternion_wxyz"][2].get<double>(), t["quaternion_wxyz"][3].get<double>());
  CHECK(q.w() >= 0);
  CHECK(q.toRotationMatrix().isApprox(r.camera_to_end.linear(), 1e-12));
  CHECK(j["units"] == Json{{"length", "mm"}, {"angle", "deg"}});
  CHECK(j["rotation"] == "Rz*Ry*Rx");
  CHECK(j["method"] == "danish-svd");
  CHECK(j["suspect_touch_points"] == Json::array({15, 4}));
  CHECK(j["axis_errors"]["y"]["max"] == r.axis_errors.y.max);
  CHECK(j["diagnostics"][0]["severity"] == "warning");
}

TEST_CASE("a minimal hand-written result document is enough for camera_to_end") {
  const Parsed<HandEyeResult> parsed = parse_result_document_text(R"({
    "success": true, "method": "robust", "units": {"length": "m", "angle": "rad"},
    "rotation": "rotvec",
    "camera_to_end": {"matrix": [[0, -1, 0, 0.03], [1, 0, 0, -0.04], [0, 0, 1, 0.09],
                                 [0, 0, 0, 1]]}})");
  INFO(format_errors(parsed.errors));
  REQUIRE(parsed.ok());
  CHECK(parsed.value->format.units.length == LengthUnit::metre);
  CHECK(parsed.value->camera_to_end.translation() == Eigen::Vector3d(0.03, -0.04, 0.09));
  CHECK(parsed.value->camera_to_end.linear()(0, 1) == -1.0);
  CHECK(parsed.value->points.empty());
}

TEST_CASE("a result document whose camera_to_end is inconsistent or not rigid is rejected") {
  std::mt19937 rng(3);
  const Json good = result_document_to_json(full_result(rng, {RotationConvention::kuka_abc, {}}));
  auto errors_after = [&](auto edit) {
    Json j = good;
    edit(j);
    return parse_result_document(j).errors;
  };
  auto names = [](const std::vector<DocumentError>& errors, const std::string& field) {
    for (const DocumentError& e : errors)
      if (e.field == field) return true;
    return false;
  };
  CHECK(names(errors_after([](Json& j) { j["camera_to_end"]["matrix"][0][0] = 2.0; }),
              "camera_to_end.matrix"));
  CHECK(names(errors_after([](Json& j) { j["camera_to_end"]["matrix"][3][0] = 0.5; }),
              "camera_to_end.matrix[3]"));
  CHECK(names(errors_after([](Json& j) { j["camera_to_end"]["translation"][1] = 999.0; }),
              "camera_to_end.translation"));
  CHECK(names(errors_after([](Json& j) { j["camera_to_end"]["rotation"][0] = 1.0; }),
              "camera_to_end.rotation"));
  CHECK(names(errors_after([](Json& j) { j["camera_to_end"]["quaternion_wxyz"][1] = 0.5; }),
              "camera_to_end.quaternion_wxyz"));
  CHECK(names(errors_after([](Json& j) { j["camera_to_end"].erase("matrix"); }),
              "camera_to_end.matrix"));
  CHECK(names(errors_after([](Json& j) { j.erase("success"); }), "success"));
  CHECK(names(errors_after([](Json& j) { j["method"] = "magic"; }), "method"));
  CHECK(names(errors_after([](Json& j) { j["points"][1]["weight"] = "1"; }), "points[1].weight"));
  CHECK(names(errors_after([](Json& j) { j["diagnostics"][0]["severity"] = "fatal"; }),
              "diagnostics[0].severity"));
  CHECK(names(errors_after([](Json& j) { j["extra"] = 1; }), "extra"));
}

TEST_CASE("non-finite statistics of a failed result survive the round trip as null") {
  std::mt19937 rng(9);
  HandEyeResult r = full_result(rng, {});
  r.success = false;
  r.rms_error = std::numeric_limits<double>::quiet_NaN();
  r.points[0].error = std::numeric_limits<double>::infinity();
  const Json j = result_document_to_json(r);
  CHECK(j["rms_error"].is_null());
  const Parsed<HandEyeResult> parsed = parse_result_document_text(to_pretty_text(j));
  INFO(format_errors(parsed.errors));
  REQUIRE(parsed.ok());
  CHECK(std::isnan(parsed.value->rms_error));
  CHECK(std::isnan(parsed.value->points[0].error));
  CHECK_FALSE(parsed.value->success);
}
