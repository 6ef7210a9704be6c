// Random mutations of valid documents (values replaced by other types, keys dropped or added,
// arrays grown or cut, text truncated or corrupted) never crash or throw: each parse either
// succeeds, and then round-trips, or returns errors with messages.
#include <catch2/catch.hpp>
#include <functional>
#include <random>

#include "handeye/api/problem_document.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/api/tcp_document.hpp"
#include "sample_documents.hpp"

using namespace handeye;
using namespace handeye::api;

namespace {

void collect(Json& node, std::vector<Json*>& out) {
  out.push_back(&node);
  if (node.is_structured())
    for (Json& child : node) collect(child, out);
}

Json random_value(std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 9);
  switch (kind(rng)) {
    case 0:
      return nullptr;
    case 1:
      return true;
    case 2:
      return "text";
    case 3:
      return -1;
    case 4:
      return 1e308;
    case 5:
      return Json::array({1, 2, 3});
    case 6:
      return Json::object({{"k", 1}});
    case 7:
      return std::numeric_limits<double>::quiet_NaN();
    case 8:
      return 123456789012345678ULL;
    default:
      return 0.5;
  }
}

void mutate(Json& document, std::mt19937& rng) {
  std::vector<Json*> nodes;
  collect(document, nodes);
  Json& node = *nodes[std::uniform_int_distribution<std::size_t>(0, nodes.size() - 1)(rng)];
  switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
    case 0:
      node = random_value(rng);
      break;
    case 1:  // drop a member or an element
      if (node.is_object() && !node.empty())
        node.erase(node.begin());
      else if (node.is_array() && !node.empty())
        node.erase(node.begin() + std::uniform_int_distribution<int>(0, node.size() - 1)(rng));
      break;
    case 2:  // add a member or an element
      if (node.is_object())
        node["extra"] = random_value(rng);
      else if (node.is_array())
        node.push_back(node.empty() ? random_value(rng) : node[0]);
      break;
    case 3:
      if (node.is_array()) node = Json::array();
      break;
    default:
      if (node.is_number()) node = node.get<double>() * -1e6;
      break;
  }
}

std::string corrupt_text(std::string text, std::mt19937& rng) {
  std::uniform_int_distribution<std::size_t> at(0, text.size() - 1);
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0:
      text.resize(at(rng));
      break;
    case 1:
      text[at(rng)] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(rng));
      break;
    default:
      text.insert(at(rng), std::uniform_int_distribution<int>(0, 1)(rng) ? "\"" : "{");
      break;
  }
  return text;
}

template <class T>
void check_outcome(const Parsed<T>& parsed, const std::function<Json(const T&)>& write,
                   const std::function<Parsed<T>(const Json&)>& parse) {
  if (parsed.ok()) {
    CHECK(parsed.errors.empty());
    const Json written = write(*parsed.value);
    const Parsed<T> again = parse(written);
    INFO(written.dump());
    INFO(format_errors(again.errors));
    CHECK(again.ok());
  } else {
    REQUIRE_FALSE(parsed.errors.empty());
    for (const DocumentError& e : parsed.errors) CHECK_FALSE(e.message.empty());
  }
}

template <class T>
void fuzz(const Json& valid, const std::function<Parsed<T>(const Json&)>& parse,
          const std::function<Parsed<T>(std::string_view)>& parse_text,
          const std::function<Json(const T&)>& write, unsigned seed) {
  std::mt19937 rng(seed);
  REQUIRE(parse(valid).ok());
  int rejected = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    Json doc = valid;
    const int mutations = std::uniform_int_distribution<int>(1, 3)(rng);
    for (int m = 0; m < mutations; ++m) mutate(doc, rng);
    Parsed<T> parsed;
    REQUIRE_NOTHROW(parsed = parse(doc));
    check_outcome(parsed, write, parse);
    rejected += parsed.ok() ? 0 : 1;

    const std::string text = corrupt_text(to_pretty_text(valid), rng);
    REQUIRE_NOTHROW(parsed = parse_text(text));
    check_outcome(parsed, write, parse);
  }
  // The mutations mostly break the document; a fuzzer that never breaks it tests nothing.
  CHECK(rejected > 500);
}

}  // namespace

TEST_CASE("mutated problem documents never crash the parser") {
  fuzz<ProblemDocument>(
      test::sample_problem_json(), [](const Json& j) { return parse_problem_document(j); },
      [](std::string_view t) { return parse_problem_document_text(t); },
      [](const ProblemDocument& d) { return problem_document_to_json(d); }, 1);
}

TEST_CASE("mutated TCP documents never crash the parser") {
  fuzz<TcpDocument>(
      test::sample_tcp_json(), [](const Json& j) { return parse_tcp_document(j); },
      [](std::string_view t) { return parse_tcp_document_text(t); },
      [](const TcpDocument& d) { return tcp_document_to_json(d); }, 2);
}

TEST_CASE("mutated result documents never crash the parser") {
  HandEyeResult r;
  r.success = true;
  r.camera_to_end.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  r.camera_to_end.translation() = Eigen::Vector3d(30, -40, 90);
  r.points.push_back({"c01", 0, Eigen::Vector3d(0.1, 0.2, -0.1), 0.245, 1.0});
  r.captures.push_back({"c01", 0.245});
  r.suspect_touch_points = {3};
  r.diagnostics.push_back({Severity::warning, "w", "message", "touch_points[3]"});
  fuzz<HandEyeResult>(
      result_document_to_json(r), [](const Json& j) { return parse_result_document(j); },
      [](std::string_view t) { return parse_result_document_text(t); },
      [](const HandEyeResult& x) { return result_document_to_json(x); }, 3);
}
