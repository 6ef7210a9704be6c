#pragma once
// What a document parser returns: the value when the document is valid, otherwise every problem
// found, each naming the offending field by a JSON path ("captures[2].points[0].camera[1]").
#include <optional>
#include <string>
#include <vector>

namespace handeye::api {

struct DocumentError {
  std::string field;  // JSON path, "" for the document as a whole
  std::string message;
};

template <class T>
struct Parsed {
  std::optional<T> value;  // set exactly when `errors` is empty
  std::vector<DocumentError> errors;

  bool ok() const { return value.has_value(); }
};

// One line per error, "field: message" (or just the message for the whole document).
std::string format_errors(const std::vector<DocumentError>& errors);

}  // namespace handeye::api
