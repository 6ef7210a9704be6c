#pragma once
// Where a document's text comes from: a file, or standard input for "-".
#include <string>

#include "handeye/api/document_error.hpp"

namespace handeye::api {

// The whole text, or one error naming the path and the reason ("cannot read x.json: No such
// file or directory"). Documents are small: anything beyond 64 MiB is refused.
Parsed<std::string> read_document_source(const std::string& path_or_dash);

}  // namespace handeye::api
