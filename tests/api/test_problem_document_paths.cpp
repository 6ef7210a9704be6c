// The two ways a problem document's text is read: straight from the text (the tape, the daemon's
// hot path) and through a JSON tree (parse_json_text + parse_problem_document). Fed the same
// valid and broken texts, they must give the same document or the same errors, in the same
// order, with the same syntax/field classification.
#include <catch2/catch.hpp>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "handeye/api/problem_document.hpp"
#include "sample_documents.hpp"

using namespace handeye;
using namespace handeye::api;

namespace {

// The reference: the tree path as the daemon used it before the tape.
ProblemText read_via_tree(std::string_view text) {
  ProblemText out;
  Parsed<Json> json = parse_json_text(text);
  if (!json.ok()) {
    out.document.errors = json.errors;
    out.malformed = true;
    return out;
  }
  out.document = parse_problem_document(*json.value);
  return out;
}

struct Tally {
  int texts = 0, without_tree = 0, valid = 0;
};

void check_same(const std::string& text, Tally& tally) {
  const ProblemText fast = read_problem_document_text(text);
  const ProblemText tree = read_via_tree(text);
  INFO(text);
  INFO("text path: " << format_errors(fast.document.errors));
  INFO("tree path: " << format_errors(tree.document.errors));
  ++tally.texts;
  tally.without_tree += fast.without_tree ? 1 : 0;
  REQUIRE(fast.malformed == tree.malformed);
  REQUIRE(fast.document.ok() == tree.document.ok());
  REQUIRE(fast.document.errors.size() == tree.document.errors.size());
  for (std::size_t i = 0; i < fast.document.errors.size(); ++i) {
    CHECK(fast.document.errors[i].field == tree.document.errors[i].field);
    CHECK(fast.document.errors[i].message == tree.document.errors[i].message);
  }
  if (fast.document.ok()) {
    ++tally.valid;
    // Exact: doubles compare bit for bit, the verbatim truth member for member.
    CHECK(problem_document_to_json(*fast.document.value) ==
          problem_document_to_json(*tree.document.value));
  }
}

Json rich_problem() {
  Json doc = test::sample_problem_json();
  doc["description"] = "bench cell 3";
  doc["truth"] = {{"camera_to_end", {{"matrix", {{1, 0, 0, 30}, {0, 1, 0, -40}}}}},
                  {"seed", 7},
                  {"note", nullptr},
                  {"flags", {true, false}}};
  doc["solver"] = {
      {"method", "robust"},        {"max_iterations", 50},
      {"tolerance", 1e-9},         {"weight", {{"function", "igg3"}, {"k0", 1.5}, {"k1", 3.0}}},
      {"screening_alpha", 0.05},   {"min_inlier_touch_points", 3},
      {"lm_loss", "huber"},        {"lm_loss_scale", 0.0},
      {"check_conventions", false}};
  return doc;
}

void collect(Json& node, std::vector<Json*>& out) {
  out.push_back(&node);
  if (node.is_structured())
    for (Json& child : node) collect(child, out);
}

const std::string kMarker = "@@replace@@";

// The document's text with node number `n` (pre-order) replaced by the raw text `replacement`
// (raw so that it can be what no tree holds: 1e400, -0, a repeated key, an escape).
std::string with_node_replaced(const Json& document, std::size_t n, const std::string& raw) {
  Json copy = document;
  std::vector<Json*> nodes;
  collect(copy, nodes);
  *nodes[n] = kMarker;
  std::string text = copy.dump();
  text.replace(text.find("\"" + kMarker + "\""), kMarker.size() + 2, raw);
  return text;
}

std::size_t node_count(const Json& document) {
  Json copy = document;
  std::vector<Json*> nodes;
  collect(copy, nodes);
  return nodes.size();
}

// Values of every type and every edge the readers distinguish.
const std::vector<std::string> kReplacements = {"null",
                                                "true",
                                                "false",
                                                "0",
                                                "-0",
                                                "1",
                                                "-1",
                                                "0.5",
                                                "-0.5",
                                                "1.0",
                                                "1E2",
                                                "1e-2",
                                                "2.5e+3",
                                                "2147483647",
                                                "2147483648",
                                                "-2147483648",
                                                "-2147483649",
                                                "9223372036854775807",
                                                "9223372036854775808",
                                                "-9223372036854775808",
                                                "-9223372036854775809",
                                                "18446744073709551615",
                                                "18446744073709551616",
                                                "1e308",
                                                "1e400",
                                                "-1e400",
                                                "1e-400",
                                                "4.9e-324",
                                                "0.1000000000000000055511151231257827",
                                                "123456789012345678901234567890",
                                                "\"\"",
                                                "\"x\"",
                                                "\"mm\"",
                                                "\"deg\"",
                                                "\"rad\"",
                                                "\"m\"",
                                                "\"rotvec\"",
                                                "\"quaternion\"",
                                                "\"igg1\"",
                                                "\"a\\u0041\"",
                                                "\"tab\\t\"",
                                                "\"\xc3\xa9\"",
                                                "\"\xff\"",
                                                "[]",
                                                "{}",
                                                "[1,2,3]",
                                                "[1,2,\"3\"]",
                                                "[1e400,2,3]",
                                                "[null,2,3]",
                                                "[1,2,3,4,5,6]",
                                                "[1,2,3,4,5,6,7]",
                                                "[500,0,400,400,0,0]",
                                                "[500,0,400,0,0,7]",
                                                "[1,0,0,1,0,0,0]",
                                                "{\"k\":1}",
                                                "{\"index\":0}",
                                                "{\"index\":0,\"base\":[1,2,3]}",
                                                "{\"index\":0,\"index\":1}",
                                                "{\"a\":1,\"a\":2}",
                                                "[{\"index\":0,\"camera\":[1,2,3]}]",
                                                "01",
                                                "1.",
                                                ".5",
                                                "+1",
                                                "-",
                                                "tru",
                                                "nul",
                                                "[1,]",
                                                "{,}",
                                                "{\"a\" 1}",
                                                "NaN",
                                                "Infinity"};

}  // namespace

TEST_CASE("problem text: the tape and the tree give the same document and errors") {
  Tally tally;
  for (const Json& document : {test::sample_problem_json(), rich_problem()}) {
    check_same(document.dump(), tally);
    check_same(to_pretty_text(document), tally);
    REQUIRE(read_problem_document_text(document.dump()).without_tree);
    REQUIRE(read_problem_document_text(document.dump()).document.ok());

    const std::size_t nodes = node_count(document);
    for (std::size_t n = 0; n < nodes; ++n)
      for (const std::string& raw : kReplacements)
        check_same(with_node_replaced(document, n, raw), tally);

    // Every member dropped, an unknown one added, and a key repeated, in every object.
    std::vector<Json*> all;
    Json copy = document;
    collect(copy, all);
    for (std::size_t n = 0; n < all.size(); ++n) {
      if (!all[n]->is_object() || all[n]->empty()) continue;
      for (std::size_t m = 0; m < all[n]->size(); ++m) {
        Json dropped = document;
        std::vector<Json*> d;
        collect(dropped, d);
        auto member = d[n]->begin();
        std::advance(member, static_cast<std::ptrdiff_t>(m));
        d[n]->erase(member.key());
        check_same(dropped.dump(), tally);
      }
      Json extra = document;
      std::vector<Json*> e;
      collect(extra, e);
      (*e[n])["extra"] = 1;
      check_same(extra.dump(), tally);
      const std::string first_key = e[n]->begin().key();
      (*e[n])["extra"] = kMarker;
      std::string repeated = extra.dump();
      repeated.replace(repeated.find("\"extra\":\"" + kMarker + "\""),
                       std::string("\"extra\":\"").size() + kMarker.size() + 1,
                       "\"" + first_key + "\":1");
      check_same(repeated, tally);
    }
  }
  // The comparison means something only when the tape really read most of them.
  INFO(tally.texts << " texts, " << tally.without_tree << " without a tree, " << tally.valid
                   << " valid");
  CHECK(tally.without_tree > tally.texts / 2);
  CHECK(tally.valid > 100);
}

TEST_CASE("problem text: truncated, corrupted, deep and wide texts read the same both ways") {
  Tally tally;
  const std::string text = rich_problem().dump();
  for (std::size_t n = 0; n <= text.size(); ++n) check_same(text.substr(0, n), tally);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> at(0, text.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string broken = text;
    broken[at(rng)] = static_cast<char>(byte(rng));
    check_same(broken, tally);
    broken = text;
    broken.insert(at(rng), 1, " {}[],:\"0e-.\\"[trial % 13]);
    check_same(broken, tally);
  }
  // Around the tree parser's depth limit (64 containers) and the tape's member limit (64).
  for (int depth = 60; depth <= 68; ++depth) {
    Json doc = test::sample_problem_json();
    doc["truth"] = kMarker;
    std::string nested = std::string(static_cast<std::size_t>(depth - 2), '[') + "1" +
                         std::string(static_cast<std::size_t>(depth - 2), ']');
    std::string t = doc.dump();
    t.replace(t.find("\"" + kMarker + "\""), kMarker.size() + 2, "{\"a\":" + nested + "}");
    check_same(t, tally);
  }
  for (int members = 60; members <= 70; ++members) {
    Json doc = test::sample_problem_json();
    Json truth = Json::object();
    for (int m = 0; m < members; ++m) truth["k" + std::to_string(m)] = m;
    doc["truth"] = truth;
    check_same(doc.dump(), tally);
  }
  check_same("", tally);
  check_same("   ", tally);
  check_same("\xef\xbb\xbf" + text, tally);  // a byte-order mark: the tree parser skips it
  check_same(text + " x", tally);
  check_same(text + "\n\t\r ", tally);
  check_same("[" + text + "]", tally);
  check_same("7", tally);
  INFO(tally.texts << " texts, " << tally.without_tree << " without a tree");
  CHECK(tally.without_tree > 1000);
}
