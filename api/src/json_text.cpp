#include "handeye/api/json_text.hpp"

#include <set>
#include <string>
#include <vector>

namespace handeye::api {
namespace {

// No document of ours nests deeper than a handful of levels; a bound keeps hostile input cheap.
constexpr int kMaxDepth = 64;

struct TooDeep {};

// Where the parser is, so a repeated key can be named by its path.
struct Frame {
  bool is_array = false;
  std::string path;
  std::set<std::string> keys;
  std::string key;
  std::size_t next_index = 0;
};

std::string member_path(const std::string& object_path, const std::string& key) {
  return object_path.empty() ? key : object_path + "." + key;
}

}  // namespace

Parsed<Json> parse_json_text(std::string_view text) {
  Parsed<Json> out;
  std::vector<Frame> stack;
  std::vector<DocumentError> duplicates;

  auto child_path = [&]() -> std::string {
    if (stack.empty()) return "";
    const Frame& f = stack.back();
    return f.is_array ? f.path + "[" + std::to_string(f.next_index) + "]"
                      : member_path(f.path, f.key);
  };
  auto value_done = [&]() {
    if (!stack.empty() && stack.back().is_array) ++stack.back().next_index;
  };
  const Json::parser_callback_t callback = [&](int depth, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start: {
        if (depth >= kMaxDepth) throw TooDeep{};
        Frame f;
        f.is_array = event == E::array_start;
        f.path = child_path();
        stack.push_back(std::move(f));
        break;
      }
      case E::object_end:
      case E::array_end:
        if (!stack.empty()) stack.pop_back();
        value_done();
        break;
      case E::key: {
        if (stack.empty() || !parsed.is_string()) break;
        Frame& f = stack.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          duplicates.push_back(
              {member_path(f.path, f.key),
               "the key \"" + f.key + "\" appears more than once in this object; keep one"});
        break;
      }
      case E::value:
        value_done();
        break;
    }
    return true;
  };

  try {
    Json value = Json::parse(text.begin(), text.end(), callback);
    if (!duplicates.empty()) {
      out.errors = std::move(duplicates);
      return out;
    }
    out.value = std::move(value);
  } catch (const Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: ...".
    std::string message = e.what();
    const std::size_t start = message.find("] ");
    if (start != std::string::npos) message = message.substr(start + 2);
    out.errors.push_back({"", "invalid JSON: " + message});
  } catch (const Json::out_of_range&) {
    // A literal like 1e999: the parser was inside the value, so the frames still name it.
    out.errors.push_back({child_path(), "number out of range: must be finite"});
  } catch (const TooDeep&) {
    out.errors.push_back(
        {"", "invalid document: nested deeper than " + std::to_string(kMaxDepth) + " levels"});
  } catch (const std::exception& e) {
    out.errors.push_back({"", std::string("invalid JSON: ") + e.what()});
  }
  return out;
}

std::string to_pretty_text(const Json& document) {
  return document.dump(2, ' ', false, Json::error_handler_t::replace);
}

}  // namespace handeye::api
