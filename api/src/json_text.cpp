#include "handeye/api/json_text.hpp"

#include <string>
#include <vector>

namespace handeye::api {
namespace {

// No document of ours nests deeper than a handful of levels; a bound keeps hostile input cheap.
constexpr std::size_t kMaxDepth = 64;

std::string member_path(const std::string& object_path, const std::string& key) {
  return object_path.empty() ? key : object_path + "." + key;
}

// Builds the value from the parser's SAX events (the library's own DOM builder keeps the last
// of a repeated key silently). A repeated key is found by the insertion itself: objects are
// small ordered maps, so no key set and no path strings are kept; paths are spelled only for
// an error, from the containers being built.
class StrictBuilder {
 public:
  Json root;
  std::vector<DocumentError> errors;
  bool too_deep = false;

  bool null() { return put(Json(nullptr)); }
  bool boolean(bool v) { return put(Json(v)); }
  bool number_integer(Json::number_integer_t v) { return put(Json(v)); }
  bool number_unsigned(Json::number_unsigned_t v) { return put(Json(v)); }
  bool number_float(Json::number_float_t v, const std::string&) { return put(Json(v)); }
  bool string(Json::string_t& v) { return put(Json(std::move(v))); }
  bool binary(Json::binary_t& v) { return put(Json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(Json::string_t& k) {
    Frame& f = frames_.back();
    auto [it, inserted] = f.container->get_ref<Json::object_t&>().emplace(k, nullptr);
    f.key = &it->first;
    f.slot = &it->second;
    if (!inserted) {
      const std::string path = path_to(frames_.size());
      errors.push_back(
          {path, "the key \"" + k + "\" appears more than once in this object; keep one"});
    }
    return true;
  }

  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    errors.clear();
    if (e.id == 406) {
      // A literal like 1e999: the frames still name the value it was to become.
      errors.push_back({path_to(frames_.size()), "number out of range: must be finite"});
      return false;
    }
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: ...".
    std::string message = e.what();
    const std::size_t start = message.find("] ");
    if (start != std::string::npos) message = message.substr(start + 2);
    errors.push_back({"", "invalid JSON: " + message});
    return false;
  }

 private:
  struct Frame {
    Json* container;
    const std::string* key = nullptr;  // object: the member being read
    Json* slot = nullptr;              // object: where that member's value goes
  };

  // Where the next value goes: the member slot of an object, the end of an array, the root.
  Json* place(Json value) {
    if (frames_.empty()) {
      root = std::move(value);
      return &root;
    }
    Frame& f = frames_.back();
    if (f.container->is_array()) {
      auto& array = f.container->get_ref<Json::array_t&>();
      array.push_back(std::move(value));
      return &array.back();
    }
    *f.slot = std::move(value);
    return f.slot;
  }
  bool put(Json value) {
    place(std::move(value));
    return true;
  }
  bool open(Json container) {
    if (frames_.size() >= kMaxDepth) {
      too_deep = true;
      return false;
    }
    Json* placed = place(std::move(container));
    frames_.push_back({placed});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  // JSON path of the value being read inside the first `depth` frames: an ancestor's child in
  // progress is its last element (arrays) or its current member (objects); in the innermost
  // frame the next element of an array is about to be appended.
  std::string path_to(std::size_t depth) const {
    std::string path;
    for (std::size_t i = 0; i < depth; ++i) {
      const Frame& f = frames_[i];
      if (f.container->is_array()) {
        const std::size_t n = f.container->size();
        const std::size_t index = i + 1 < depth ? n - 1 : n;
        // append, not operator+: GCC 12 warns falsely (-Wrestrict) on literal + string here.
        path.append("[").append(std::to_string(index)).append("]");
      } else if (f.key) {
        path = member_path(path, *f.key);
      }
    }
    return path;
  }

  std::vector<Frame> frames_;
};

}  // namespace

Parsed<Json> parse_json_text(std::string_view text) {
  Parsed<Json> out;
  StrictBuilder builder;
  bool ok = false;
  try {
    ok = Json::sax_parse(text.begin(), text.end(), &builder);
  } catch (const std::exception& e) {
    builder.errors = {{"", std::string("invalid JSON: ") + e.what()}};
  }
  if (builder.too_deep) {
    out.errors.push_back(
        {"", "invalid document: nested deeper than " + std::to_string(kMaxDepth) + " levels"});
    return out;
  }
  if (!builder.errors.empty() || !ok) {
    out.errors = std::move(builder.errors);
    if (out.errors.empty()) out.errors.push_back({"", "invalid JSON"});
    return out;
  }
  out.value = std::move(builder.root);
  return out;
}

std::string to_pretty_text(const Json& document) {
  return document.dump(2, ' ', false, Json::error_handler_t::replace);
}

}  // namespace handeye::api
