#pragma once
// JSON text -> value, strictly: a syntax error names its line and column, and a key repeated in
// one object is an error (the JSON library would silently keep the last one).
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "handeye/api/document_error.hpp"

namespace handeye::api {

// Every document is an ordered JSON object: written keys keep the documented order.
using Json = nlohmann::ordered_json;

Parsed<Json> parse_json_text(std::string_view text);

// "a string", "an array", ... for messages "expected X, got Y" (both JSON flavours: the
// documents' ordered one and the daemon's).
template <class AnyJson>
std::string describe_type(const AnyJson& value) {
  if (value.is_null()) return "null";
  if (value.is_object()) return "an object";
  if (value.is_array()) return "an array";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  return "an unsupported value";
}

// Pretty JSON (2-space indent) that never throws: invalid UTF-8 is replaced, not fatal.
std::string to_pretty_text(const Json& document);

}  // namespace handeye::api
