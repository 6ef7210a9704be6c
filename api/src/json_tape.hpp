#pragma once
// JSON text read into one flat array of nodes, no tree of heap values (private to api): the
// daemon's hot path reads a problem document from it. It accepts a strict subset of what
// parse_json_text accepts and gives the same values; for anything else (a syntax error, a
// repeated key, a string escape or a byte outside printable ASCII, a number out of range,
// nesting past the tree parser's depth limit, a very large object) `parse` returns false and
// the caller takes the tree path, whose parser names the error. So the tape never decides an
// error and never needs an error message of its own.
//
// TapeValue offers the same reading vocabulary as the tree (document_reader.hpp): the
// documents' readers are templates over the value, so one definition reads both.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "handeye/api/json_text.hpp"

namespace handeye::api::detail {

class TapeValue;

class JsonTape {
 public:
  // True when the text is one JSON value of the accepted subset (see above).
  bool parse(std::string_view text);
  TapeValue root() const;

 private:
  friend class TapeValue;
  friend class TapeParser;
  enum class Kind : std::uint8_t {
    null,
    boolean,
    integer,
    unsigned_integer,
    real,
    string,
    array,
    object,
    key
  };
  struct Node {
    Kind kind = Kind::null;
    bool boolean = false;
    std::uint32_t count = 0;  // string/key: bytes; array: elements; object: members
    std::uint32_t end = 0;    // index one past this value's subtree
    union {
      double real;
      std::int64_t integer;
      std::uint64_t unsigned_integer;
      const char* text;  // string/key: into the parsed text (which must outlive the tape)
    };
    Node() : real(0.0) {}
  };
  std::vector<Node> nodes_;
};

// One value of a tape (cheap to copy: the tape and an index).
class TapeValue {
 public:
  TapeValue(const JsonTape& tape, std::uint32_t index) : tape_(&tape), index_(index) {}

  bool is_null() const { return kind() == Kind::null; }
  bool is_boolean() const { return kind() == Kind::boolean; }
  bool is_string() const { return kind() == Kind::string; }
  bool is_array() const { return kind() == Kind::array; }
  bool is_object() const { return kind() == Kind::object; }
  // As the JSON library: "integer" covers both signed and unsigned integer literals.
  bool is_number() const { return is_number_integer() || kind() == Kind::real; }
  bool is_number_integer() const {
    return kind() == Kind::integer || kind() == Kind::unsigned_integer;
  }
  bool is_number_unsigned() const { return kind() == Kind::unsigned_integer; }

  double as_double() const;
  std::int64_t as_signed() const { return node().integer; }
  std::uint64_t as_unsigned() const { return node().unsigned_integer; }
  bool as_bool() const { return node().boolean; }
  std::string_view as_string_view() const { return {node().text, node().count}; }
  // The subtree as a tree value (for a document's verbatim parts, and messages).
  Json to_json() const;

  // Arrays: the element count; objects: the member count.
  std::size_t size() const { return node().count; }
  bool empty() const { return size() == 0; }

  // The elements of an array, in order.
  class iterator {
   public:
    iterator(const JsonTape* tape, std::uint32_t index) : tape_(tape), index_(index) {}
    TapeValue operator*() const { return {*tape_, index_}; }
    iterator& operator++() {
      index_ = tape_->nodes_[index_].end;
      return *this;
    }
    bool operator!=(const iterator& other) const { return index_ != other.index_; }

   private:
    const JsonTape* tape_;
    std::uint32_t index_;
  };
  iterator begin() const { return {tape_, is_array() ? index_ + 1 : node().end}; }
  iterator end() const { return {tape_, node().end}; }

  // The member `key` of an object (none for a non-object).
  std::optional<TapeValue> find(std::string_view key) const;
  // Calls f(key) for each member of an object, in document order.
  template <class F>
  void for_each_key(F f) const {
    if (!is_object()) return;
    for (std::uint32_t k = index_ + 1; k < node().end; k = tape_->nodes_[k + 1].end)
      f(TapeValue(*tape_, k).as_string_view());
  }

 private:
  using Kind = JsonTape::Kind;
  const JsonTape::Node& node() const { return tape_->nodes_[index_]; }
  Kind kind() const { return node().kind; }

  const JsonTape* tape_;
  std::uint32_t index_;
};

}  // namespace handeye::api::detail
