// `handeye tcp FILE|-`: TCP four-point calibration, TCP document in, TCP result document out.
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"
#include "handeye/api/document_source.hpp"
#include "handeye/api/tcp_document.hpp"
#include "handeye/core/tcp_calibration.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kUsage =
    "usage: handeye tcp FILE|- [--report]\n"
    "\n"
    "Calibrates the tool centre point from the TCP document FILE (\"-\": standard input): the\n"
    "flange poses of >= 4 touches of one fixed point. Prints the TCP result document as JSON\n"
    "(docs/documents.md), or with --report a readable text report.\n"
    "\n"
    "Exit 0 on success; 2 on invalid input (unreadable file, bad JSON, a field error, too few\n"
    "or too similar orientations), with the reasons on standard error.\n";

void print_diagnostics(const std::vector<Diagnostic>& diagnostics, Severity severity) {
  for (const Diagnostic& d : diagnostics) {
    if (d.severity != severity) continue;
    std::fprintf(stderr, "handeye tcp: %s [%s]%s%s: %s\n", std::string(to_string(severity)).c_str(),
                 d.code.c_str(), d.field.empty() ? "" : " ", d.field.c_str(), d.message.c_str());
  }
}

int run(const std::vector<std::string>& args) {
  std::string path;
  bool text_report = false, have_path = false;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (a == "--report") {
      text_report = true;
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "handeye tcp: unknown option '%s'\n\n%s", a.c_str(), kUsage);
      return kExitInvalidInput;
    } else if (have_path) {
      std::fprintf(stderr, "handeye tcp: one TCP document at a time, got '%s' and '%s'\n",
                   path.c_str(), a.c_str());
      return kExitInvalidInput;
    } else {
      path = a;
      have_path = true;
    }
  }
  if (!have_path) {
    std::fprintf(stderr, "handeye tcp: which TCP document? (FILE, or - for stdin)\n\n%s", kUsage);
    return kExitInvalidInput;
  }
  const std::string source = path == "-" ? "<stdin>" : path;
  const api::Parsed<std::string> text = api::read_document_source(path);
  if (!text.ok()) {
    for (const api::DocumentError& e : text.errors)
      std::fprintf(stderr, "handeye tcp: %s\n", e.message.c_str());
    return kExitInvalidInput;
  }
  const api::Parsed<api::TcpDocument> doc = api::parse_tcp_document_text(*text.value);
  if (!doc.ok()) {
    for (const api::DocumentError& e : doc.errors)
      std::fprintf(stderr, "handeye tcp: %s: %s%s%s\n", source.c_str(), e.field.c_str(),
                   e.field.empty() ? "" : ": ", e.message.c_str());
    return kExitInvalidInput;
  }
  const TcpResult result = solve_tcp(doc.value->options, doc.value->problem);
  if (text_report)
    std::fputs(report(result).c_str(), stdout);
  else
    std::printf("%s\n", api::to_pretty_text(api::tcp_result_document_to_json(result)).c_str());
  print_diagnostics(result.diagnostics, Severity::warning);
  if (!result.success) {
    print_diagnostics(result.diagnostics, Severity::error);
    return kExitInvalidInput;
  }
  return kExitOk;
}

const CommandRegistrar registrar({"tcp", "TCP four-point calibration from a TCP document", run});

}  // namespace
}  // namespace handeye::cli
