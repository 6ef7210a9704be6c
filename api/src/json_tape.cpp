#include "json_tape.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace handeye::api::detail {

// The tree parser's limit (json_text.cpp): deeper text goes there to be refused with its message.
constexpr int kMaxDepth = 64;
// Repeated keys are found by comparing with the earlier keys of the object; past this many
// members the tree parser takes over (documents' objects have a handful).
constexpr std::uint32_t kMaxMembers = 64;

class TapeParser {
 public:
  TapeParser(std::string_view text, std::vector<JsonTape::Node>& nodes)
      : p_(text.data()), end_(text.data() + text.size()), nodes_(nodes) {}

  bool document() {
    if (!value()) return false;
    skip_space();
    return p_ == end_;
  }

 private:
  using Kind = JsonTape::Kind;
  using Node = JsonTape::Node;

  void skip_space() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }

  std::uint32_t push(Kind kind) {
    nodes_.emplace_back();
    nodes_.back().kind = kind;
    return static_cast<std::uint32_t>(nodes_.size() - 1);
  }
  void close(std::uint32_t index) { nodes_[index].end = static_cast<std::uint32_t>(nodes_.size()); }

  bool value() {
    skip_space();
    if (p_ == end_) return false;
    switch (*p_) {
      case '{':
        return object();
      case '[':
        return array();
      case '"':
        return string(Kind::string);
      case 't':
        return literal("true", Kind::boolean, true);
      case 'f':
        return literal("false", Kind::boolean, false);
      case 'n':
        return literal("null", Kind::null, false);
      default:
        return number();
    }
  }

  bool literal(std::string_view word, Kind kind, bool truth) {
    if (static_cast<std::size_t>(end_ - p_) < word.size() ||
        std::memcmp(p_, word.data(), word.size()) != 0)
      return false;
    p_ += word.size();
    const std::uint32_t i = push(kind);
    nodes_[i].boolean = truth;
    close(i);
    return true;
  }

  // Printable ASCII only, no escapes: then the bytes are the value (anything else: tree path).
  bool string(Kind kind) {
    const char* start = ++p_;
    while (p_ != end_ && *p_ != '"') {
      const unsigned char c = static_cast<unsigned char>(*p_);
      if (c < 0x20 || c >= 0x80 || c == '\\') return false;
      ++p_;
    }
    if (p_ == end_) return false;
    const std::uint32_t i = push(kind);
    nodes_[i].text = start;
    nodes_[i].count = static_cast<std::uint32_t>(p_ - start);
    ++p_;
    close(i);
    return true;
  }

  static bool digit(char c) { return c >= '0' && c <= '9'; }

  // The JSON number grammar, then the library's types: an integer literal is signed when it has
  // a minus, unsigned otherwise, and a double when it overflows 64 bits; doubles are correctly
  // rounded (std::from_chars, as strtod); a non-finite or underflowing one goes to the tree.
  bool number() {
    const char* start = p_;
    const bool negative = *p_ == '-';
    if (negative) ++p_;
    if (p_ == end_) return false;
    if (*p_ == '0') {
      ++p_;
    } else if (digit(*p_)) {
      while (p_ != end_ && digit(*p_)) ++p_;
    } else {
      return false;
    }
    bool integral = true;
    if (p_ != end_ && *p_ == '.') {
      integral = false;
      ++p_;
      if (p_ == end_ || !digit(*p_)) return false;
      while (p_ != end_ && digit(*p_)) ++p_;
    }
    if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
      integral = false;
      ++p_;
      if (p_ != end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (p_ == end_ || !digit(*p_)) return false;
      while (p_ != end_ && digit(*p_)) ++p_;
    }
    const std::uint32_t i = push(Kind::real);
    Node& node = nodes_[i];
    close(i);
    if (integral) {
      const auto parsed = negative ? std::from_chars(start, p_, node.integer)
                                   : std::from_chars(start, p_, node.unsigned_integer);
      if (parsed.ec == std::errc() && parsed.ptr == p_) {
        node.kind = negative ? Kind::integer : Kind::unsigned_integer;
        return true;
      }
      if (parsed.ec != std::errc::result_out_of_range) return false;
    }
    double x = 0.0;
    const auto parsed = std::from_chars(start, p_, x);
    if (parsed.ec != std::errc() || parsed.ptr != p_ || !std::isfinite(x)) return false;
    node.real = x;
    return true;
  }

  // A container after its opening bracket: items separated by commas up to `closing`, each read
  // by `item(container node, items so far)`; the node gets the item count.
  template <class Item>
  bool container(Kind kind, char closing, Item item) {
    if (++depth_ > kMaxDepth) return false;
    ++p_;
    const std::uint32_t i = push(kind);
    std::uint32_t count = 0;
    skip_space();
    if (p_ != end_ && *p_ == closing) {
      ++p_;
    } else {
      for (;;) {
        if (!item(i, count)) return false;
        ++count;
        skip_space();
        if (p_ == end_) return false;
        if (*p_ == closing) {
          ++p_;
          break;
        }
        if (*p_ != ',') return false;
        ++p_;
      }
    }
    nodes_[i].count = count;
    close(i);
    --depth_;
    return true;
  }

  bool array() {
    return container(Kind::array, ']', [this](std::uint32_t, std::uint32_t) { return value(); });
  }

  bool object() {
    return container(Kind::object, '}', [this](std::uint32_t object, std::uint32_t count) {
      skip_space();
      if (p_ == end_ || *p_ != '"' || count == kMaxMembers) return false;
      const std::uint32_t key = static_cast<std::uint32_t>(nodes_.size());
      if (!string(Kind::key) || repeated(object, key)) return false;
      skip_space();
      if (p_ == end_ || *p_ != ':') return false;
      ++p_;
      return value();
    });
  }

  // Whether the key at `key` equals an earlier key of the object at `object` (the bytes are the
  // keys: no escapes on the tape).
  bool repeated(std::uint32_t object, std::uint32_t key) const {
    const Node& k = nodes_[key];
    for (std::uint32_t j = object + 1; j < key; j = nodes_[j + 1].end) {
      const Node& other = nodes_[j];
      if (other.count == k.count && std::memcmp(other.text, k.text, k.count) == 0) return true;
    }
    return false;
  }

  const char* p_;
  const char* end_;
  std::vector<JsonTape::Node>& nodes_;
  int depth_ = 0;
};

bool JsonTape::parse(std::string_view text) {
  nodes_.clear();
  nodes_.reserve(text.size() / 8 + 16);
  TapeParser parser(text, nodes_);
  if (parser.document()) return true;
  nodes_.clear();
  return false;
}

TapeValue JsonTape::root() const {
  return {*this, 0};
}

double TapeValue::as_double() const {
  switch (kind()) {
    case Kind::integer:
      return static_cast<double>(node().integer);
    case Kind::unsigned_integer:
      return static_cast<double>(node().unsigned_integer);
    default:
      return node().real;
  }
}

std::optional<TapeValue> TapeValue::find(std::string_view key) const {
  if (!is_object()) return std::nullopt;
  for (std::uint32_t k = index_ + 1; k < node().end; k = tape_->nodes_[k + 1].end)
    if (TapeValue(*tape_, k).as_string_view() == key) return TapeValue(*tape_, k + 1);
  return std::nullopt;
}

Json TapeValue::to_json() const {
  switch (kind()) {
    case Kind::boolean:
      return Json(as_bool());
    case Kind::integer:
      return Json(as_signed());
    case Kind::unsigned_integer:
      return Json(as_unsigned());
    case Kind::real:
      return Json(node().real);
    case Kind::string:
    case Kind::key:
      return Json(std::string(as_string_view()));
    case Kind::array: {
      Json out = Json::array();
      for (TapeValue item : *this) out.push_back(item.to_json());
      return out;
    }
    case Kind::object: {
      Json out = Json::object();
      for (std::uint32_t k = index_ + 1; k < node().end; k = tape_->nodes_[k + 1].end)
        out[std::string(TapeValue(*tape_, k).as_string_view())] =
            TapeValue(*tape_, k + 1).to_json();
      return out;
    }
    default:
      return Json(nullptr);
  }
}

}  // namespace handeye::api::detail
