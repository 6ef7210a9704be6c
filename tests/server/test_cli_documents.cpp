// The built `handeye` binary on the examples and on bad input: solve, --compare, --report,
// tcp, example-problem. Exit codes and stderr are what a script sees.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "handeye/api/problem_document.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/api/tcp_document.hpp"

using namespace handeye;
using namespace handeye::api;

namespace {

const std::string kBinary = HANDEYE_BINARY_DIR "/server/handeye";
const std::string kExamples = HANDEYE_SOURCE_DIR "/examples/";

struct Run {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `handeye ARGS` with `input` on stdin through the shell, capturing both streams.
Run run(const std::string& args, const std::string& input = "") {
  struct stat st {};
  REQUIRE(::stat(kBinary.c_str(), &st) == 0);  // the test needs the built binary
  char dir_template[] = "/tmp/handeye_cli_XXXXXX";
  const char* dir = ::mkdtemp(dir_template);
  REQUIRE(dir != nullptr);
  const std::string in = std::string(dir) + "/in", out = std::string(dir) + "/out",
                    err = std::string(dir) + "/err";
  std::ofstream(in, std::ios::binary) << input;
  const std::string command = quote(kBinary) + " " + args + " <" + in + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  ::rmdir(dir);
  return r;
}

Eigen::Isometry3d truth_camera_to_end(const std::string& problem_text) {
  const Parsed<ProblemDocument> problem = parse_problem_document_text(problem_text);
  REQUIRE(problem.ok());
  const Json& truth = problem.value->truth["camera_to_end"];
  Json minimal = {{"success", true},
                  {"method", "robust"},
                  {"units", problem_document_to_json(*problem.value)["units"]},
                  {"rotation", std::string(to_string(problem.value->problem.format.rotation))},
                  {"camera_to_end", truth}};
  const Parsed<HandEyeResult> parsed = parse_result_document(minimal);
  INFO(format_errors(parsed.errors));
  REQUIRE(parsed.ok());
  return parsed.value->camera_to_end;
}

HandEyeResult parse_result(const std::string& text) {
  const Parsed<HandEyeResult> parsed = parse_result_document_text(text);
  INFO(format_errors(parsed.errors));
  REQUIRE(parsed.ok());
  return *parsed.value;
}

double rotation_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotation_angle_between(a.linear(), b.linear()) * 180.0 / std::numbers::pi;
}

}  // namespace

TEST_CASE("cli: solve on the paper-protocol example recovers the true camera_to_end") {
  const std::string path = kExamples + "paper_protocol.json";
  const Run r = run("solve " + quote(path));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const HandEyeResult result = parse_result(r.out);
  CHECK(result.success);
  CHECK(result.method == SolverMethod::robust);
  const Eigen::Isometry3d truth = truth_camera_to_end(slurp(path));
  const double dt = (result.camera_to_end.translation() - truth.translation()).norm();
  const double dr = rotation_deg(result.camera_to_end, truth);
  INFO("translation error " << dt << " mm, rotation error " << dr << " deg");
  CHECK(dt < 2.0);
  CHECK(dr < 0.3);
  CHECK(result.points.size() == 32);  // 4 touch points x 8 captures
  CHECK(result.suspect_touch_points.empty());

  // The same document through stdin gives the same document out.
  const Run piped = run("solve -", slurp(path));
  REQUIRE(piped.exit_code == 0);
  CHECK(piped.out == r.out);
}

TEST_CASE("cli: the robust method isolates the gross touch point the plain SVD absorbs") {
  const std::string path = kExamples + "paper_protocol_gross.json";
  const Eigen::Isometry3d truth = truth_camera_to_end(slurp(path));
  const Run robust = run("solve " + quote(path));
  INFO(robust.err);
  REQUIRE(robust.exit_code == 0);
  const HandEyeResult r = parse_result(robust.out);
  const Run svd = run("solve " + quote(path) + " --method svd");
  REQUIRE(svd.exit_code == 0);
  const HandEyeResult s = parse_result(svd.out);
  CHECK(s.method == SolverMethod::svd);
  const double robust_dt = (r.camera_to_end.translation() - truth.translation()).norm();
  const double svd_dt = (s.camera_to_end.translation() - truth.translation()).norm();
  INFO("robust " << robust_dt << " mm, svd " << svd_dt << " mm");
  CHECK(robust_dt < 2.0);
  CHECK(svd_dt > robust_dt);
  REQUIRE(r.suspect_touch_points.size() == 1);
  CHECK(r.suspect_touch_points[0] == 19);  // the fourth touch, lower right (truth.gross_touch)
}

TEST_CASE("cli: --compare prints every method side by side") {
  const Run r = run("solve " + quote(kExamples + "paper_protocol_gross.json") + " --compare");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (SolverMethod m : kAllSolverMethods)
    CHECK(r.out.find("\n" + std::string(to_string(m)) + " ") != std::string::npos);
  CHECK(r.out.find("e_mean/mm") != std::string::npos);
  CHECK(r.out.find("drot/deg") != std::string::npos);
}

TEST_CASE("cli: --report prints the readable report") {
  const Run r = run("solve " + quote(kExamples + "paper_protocol.json") + " --report");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("robust") != std::string::npos);
  CHECK(r.out.find('{') == std::string::npos);
}

TEST_CASE("cli: bad input exits 2 and stderr names the file, the field and the reason") {
  Run r = run("solve /nonexistent/problem.json");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("cannot read /nonexistent/problem.json") != std::string::npos);

  r = run("solve -", "{\"units\": ");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("invalid JSON") != std::string::npos);

  Json doc = Json::parse(slurp(kExamples + "paper_protocol.json"));
  doc["captures"][2]["points"][0]["camera"][1] = "oops";
  doc["units"].erase("angle");
  r = run("solve -", doc.dump());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("captures[2].points[0].camera[1]: expected a number, got a string") !=
        std::string::npos);
  CHECK(r.err.find("units.angle: required") != std::string::npos);
  CHECK(r.out.empty());

  r = run("solve " + quote(kExamples + "paper_protocol.json") + " --method ransac");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("unknown method \"ransac\"") != std::string::npos);

  r = run("solve");
  CHECK(r.exit_code == 2);
  r = run("solve a.json --frobnicate");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--frobnicate") != std::string::npos);

  // Valid as a document, rejected by the solver (two touch points seen once each): exit 2.
  doc = Json::parse(slurp(kExamples + "paper_protocol.json"));
  doc["touch_points"] = Json::array({doc["touch_points"][0], doc["touch_points"][1]});
  doc["captures"] = Json::array({doc["captures"][0]});
  Json kept = Json::array();
  for (const Json& p : doc["captures"][0]["points"])
    if (p["index"] == doc["touch_points"][0]["index"] ||
        p["index"] == doc["touch_points"][1]["index"])
      kept.push_back(p);
  doc["captures"][0]["points"] = kept;
  r = run("solve -", doc.dump());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("error [") != std::string::npos);
}

TEST_CASE("cli: tcp on the four-point example recovers the tool tip") {
  const std::string path = kExamples + "tcp_four_point.json";
  const Run r = run("tcp " + quote(path));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Parsed<TcpResult> parsed = parse_tcp_result_document_text(r.out);
  REQUIRE(parsed.ok());
  const Parsed<TcpDocument> doc = parse_tcp_document_text(slurp(path));
  REQUIRE(doc.ok());
  const Json& truth = doc.value->truth;
  const Eigen::Vector3d tcp(truth["tcp_in_end"][0].get<double>(),
                            truth["tcp_in_end"][1].get<double>(),
                            truth["tcp_in_end"][2].get<double>());
  INFO("tcp " << parsed.value->tcp_in_end.transpose() << " truth " << tcp.transpose());
  // Touch noise 0.1 mm, gain 1/σ_min ~ 2: well inside a millimetre.
  CHECK((parsed.value->tcp_in_end - tcp).norm() < 1.0);
  CHECK(parsed.value->min_singular_value > 0.3);

  Json bad = Json::parse(slurp(path));
  bad["poses"].erase(bad["poses"].begin());
  const Run few = run("tcp -", bad.dump());
  CHECK(few.exit_code == 2);
  CHECK(few.err.find("poses: need at least 4") != std::string::npos);

  const Run report = run("tcp " + quote(path) + " --report");
  CHECK(report.exit_code == 0);
  CHECK(report.out.find("TCP in the flange frame") != std::string::npos);
}

TEST_CASE("cli: example-problem writes documents the solver reads, in any convention") {
  const Run r =
      run("example-problem --seed 5 --captures 6 --rotation quaternion --length m "
          "--angle rad --gross-touch 4:0,0,8");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const Parsed<ProblemDocument> doc = parse_problem_document_text(r.out);
  INFO(format_errors(doc.errors));
  REQUIRE(doc.ok());
  CHECK(doc.value->problem.captures.size() == 6);
  CHECK(doc.value->problem.format.units.length == LengthUnit::metre);
  CHECK(doc.value->truth["gross_touch"][0]["index"] == 4);
  const Run solved = run("solve -", r.out);
  INFO(solved.err);
  REQUIRE(solved.exit_code == 0);
  const HandEyeResult result = parse_result(solved.out);
  const Eigen::Isometry3d truth = truth_camera_to_end(r.out);
  // Both in metres.
  CHECK((result.camera_to_end.translation() - truth.translation()).norm() < 0.002);
  CHECK(rotation_deg(result.camera_to_end, truth) < 0.3);

  CHECK(run("example-problem --captures 0").exit_code == 2);
  CHECK(run("example-problem --gross-touch 7").exit_code == 2);
  const Run not_touched = run("example-problem --gross-touch 7:1,1,1");
  CHECK(not_touched.exit_code == 2);
  CHECK(not_touched.err.find("gross_errors_mm") != std::string::npos);
  CHECK(run("example-problem --rotation rotvec --angle deg").exit_code == 2);
  CHECK(run("example-tcp --poses 2").exit_code == 2);
}
