#pragma once
// Writing a document once for two sinks (private to api): each document is ONE template over a
// writer, instantiated with TreeWriter (a JSON value: the store, the tests, pretty CLI output)
// and TextWriter (compact text straight into a string: the daemon's answers, no tree). Keys,
// order and values come from the template, number and string formatting from the JSON library,
// so `TextWriter` output is byte for byte the tree's dump().
#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "handeye/api/json_text.hpp"
#include "handeye/core/diagnostic.hpp"
#include "handeye/core/pose.hpp"

namespace handeye::api::detail {

class TreeWriter {
 public:
  Json root;

  void begin_object() { open(Json::object()); }
  void begin_array() { open(Json::array()); }
  void end_object() { stack_.pop_back(); }
  void end_array() { stack_.pop_back(); }
  void key(std::string_view k) { key_ = k; }
  void value(double x) { put(Json(x)); }
  void value(int x) { put(Json(x)); }
  void value(bool x) { put(Json(x)); }
  void value(std::string_view s) { put(Json(std::string(s))); }
  void value(const char* s) { value(std::string_view(s)); }  // not the bool overload
  void null() { put(Json(nullptr)); }
  // A value built elsewhere (kept verbatim, e.g. a problem's "truth").
  void json(const Json& v) { put(v); }

 private:
  Json* put(Json v) {
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    Json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    Json& slot = parent[key_];
    slot = std::move(v);
    return &slot;
  }
  void open(Json container) { stack_.push_back(put(std::move(container))); }

  std::vector<Json*> stack_;
  std::string key_;
};

class TextWriter {
 public:
  explicit TextWriter(std::string& out) : out_(out) {}

  void begin_object() { open('{'); }
  void begin_array() { open('['); }
  void end_object() { close('}'); }
  void end_array() { close(']'); }
  void key(std::string_view k) {
    separate();
    string(k);
    out_ += ':';
    comma_ = false;
  }
  void value(double x) {
    separate();
    if (!std::isfinite(x)) {
      out_ += "null";  // as the library prints a non-finite number
      return;
    }
    char buffer[64];
    out_.append(buffer, nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, x));
  }
  void value(int x) {
    separate();
    char buffer[16];
    out_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
  }
  void value(bool x) {
    separate();
    out_ += x ? "true" : "false";
  }
  void value(std::string_view s) {
    separate();
    string(s);
  }
  void value(const char* s) { value(std::string_view(s)); }  // not the bool overload
  void null() {
    separate();
    out_ += "null";
  }
  void json(const Json& v) {
    separate();
    out_ += v.dump();
  }

 private:
  void separate() {
    if (comma_) out_ += ',';
    comma_ = true;
  }
  void open(char c) {
    separate();
    out_ += c;
    comma_ = false;
  }
  void close(char c) {
    out_ += c;
    comma_ = true;
  }
  // Plain printable ASCII is copied; anything else (escapes, UTF-8 and its validation) is left
  // to the library so both sinks write one spelling.
  void string(std::string_view s) {
    for (const char c : s) {
      // Signed or not, a byte >= 0x80 fails one of the two range tests.
      if (c < 0x20 || c >= 0x7F || c == '"' || c == '\\') {
        out_ += Json(std::string(s)).dump();
        return;
      }
    }
    const std::size_t at = out_.size();
    out_.resize(at + s.size() + 2);  // one size change instead of three appends
    char* p = out_.data() + at;
    *p = '"';
    s.copy(p + 1, s.size());
    p[s.size() + 1] = '"';
  }

  std::string& out_;
  bool comma_ = false;
};

// The small pieces every document shares.

template <class W>
void write_vector(W& w, const Eigen::Vector3d& v) {
  w.begin_array();
  w.value(v.x());
  w.value(v.y());
  w.value(v.z());
  w.end_array();
}

// A statistic: null when not finite (a failed solve), so the written document and the value
// hold the same thing (the JSON library would keep NaN in the value and print null).
template <class W>
void write_stat(W& w, double x) {
  if (std::isfinite(x))
    w.value(x);
  else
    w.null();
}

template <class W>
void write_stat_vector(W& w, const Eigen::Vector3d& v) {
  w.begin_array();
  for (int i = 0; i < 3; ++i) write_stat(w, v[i]);
  w.end_array();
}

template <class W>
void write_units(W& w, const Units& units) {
  w.begin_object();
  w.key("length");
  w.value(to_string(units.length));
  w.key("angle");
  w.value(to_string(units.angle));
  w.end_object();
}

template <class W>
void write_diagnostics(W& w, const std::vector<Diagnostic>& diagnostics) {
  w.begin_array();
  for (const Diagnostic& d : diagnostics) {
    w.begin_object();
    w.key("severity");
    w.value(to_string(d.severity));
    w.key("code");
    w.value(d.code);
    w.key("message");
    w.value(d.message);
    w.key("field");
    w.value(d.field);
    w.end_object();
  }
  w.end_array();
}

// The tree a write function produces: `tree([&](TreeWriter& w) { write_x(w, ...); })`.
template <class Write>
Json tree(Write write) {
  TreeWriter w;
  write(w);
  return std::move(w.root);
}

}  // namespace handeye::api::detail
