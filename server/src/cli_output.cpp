#include "cli_output.hpp"

#include <cstdio>

#include "command.hpp"
#include "handeye/api/document_source.hpp"

namespace handeye::cli {

std::optional<std::string> read_source(const char* command, const std::string& path) {
  api::Parsed<std::string> text = api::read_document_source(path);
  if (text.ok()) return std::move(text.value);
  for (const api::DocumentError& e : text.errors)
    std::fprintf(stderr, "handeye %s: %s\n", command, e.message.c_str());
  return std::nullopt;
}

void print_document_errors(const char* command, const std::string& source,
                           const std::vector<api::DocumentError>& errors) {
  for (const api::DocumentError& e : errors)
    std::fprintf(stderr, "handeye %s: %s: %s%s%s\n", command, source.c_str(), e.field.c_str(),
                 e.field.empty() ? "" : ": ", e.message.c_str());
}

void print_diagnostics(const char* command, const std::vector<Diagnostic>& diagnostics,
                       Severity severity) {
  for (const Diagnostic& d : diagnostics) {
    if (d.severity != severity) continue;
    std::fprintf(stderr, "handeye %s: %s [%s]%s%s: %s\n", command,
                 std::string(to_string(severity)).c_str(), d.code.c_str(),
                 d.field.empty() ? "" : " ", d.field.c_str(), d.message.c_str());
  }
}

int print_solve_outcome(const char* command, const std::string& output,
                        const std::vector<Diagnostic>& diagnostics, bool success) {
  std::fputs(output.c_str(), stdout);
  print_diagnostics(command, diagnostics, Severity::warning);
  if (success) return kExitOk;
  print_diagnostics(command, diagnostics, Severity::error);
  return kExitInvalidInput;
}

}  // namespace handeye::cli
