#pragma once
// What the document commands (solve, tcp) print: field errors and diagnostics on stderr, one a
// line, prefixed "handeye <command>: "; the result on stdout; the exit code that goes with it.
#include <optional>
#include <string>
#include <vector>

#include "handeye/api/document_error.hpp"
#include "handeye/core/diagnostic.hpp"

namespace handeye::cli {

// The text of FILE (or stdin for "-"), or nullopt after printing why it could not be read.
std::optional<std::string> read_source(const char* command, const std::string& path);
// "source: field: message" for each error of a document read from `source`.
void print_document_errors(const char* command, const std::string& source,
                           const std::vector<api::DocumentError>& errors);
// The diagnostics of `severity`: "warning [code] field: message".
void print_diagnostics(const char* command, const std::vector<Diagnostic>& diagnostics,
                       Severity severity);
// Prints `output` (the result document or the text report) on stdout, the warnings and, when
// the solve failed, the errors on stderr; returns the exit code (2 for a failed solve).
int print_solve_outcome(const char* command, const std::string& output,
                        const std::vector<Diagnostic>& diagnostics, bool success);

}  // namespace handeye::cli
