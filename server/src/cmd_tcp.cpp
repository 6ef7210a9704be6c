// `handeye tcp FILE|-`: TCP four-point calibration, TCP document in, TCP result document out.
#include <cstdio>
#include <string>
#include <vector>

#include "cli_input.hpp"
#include "cli_output.hpp"
#include "command.hpp"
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

int run(const std::vector<std::string>& args) {
  std::string path;
  bool text_report = false;
  const auto option = [&](const std::vector<std::string>& a, std::size_t& i) {
    if (a[i] != "--report") return OptionOutcome::unknown;
    text_report = true;
    return OptionOutcome::taken;
  };
  if (const std::optional<int> done =
          parse_document_arguments(args, {"tcp", "TCP document", kUsage}, option, path))
    return *done;
  const std::string source = path == "-" ? "<stdin>" : path;
  const std::optional<std::string> text = read_source("tcp", path);
  if (!text) return kExitInvalidInput;
  const api::Parsed<api::TcpDocument> doc = api::parse_tcp_document_text(*text);
  if (!doc.ok()) {
    print_document_errors("tcp", source, doc.errors);
    return kExitInvalidInput;
  }
  const TcpResult result = solve_tcp(doc.value->options, doc.value->problem);
  return print_solve_outcome(
      "tcp",
      text_report ? report(result)
                  : api::to_pretty_text(api::tcp_result_document_to_json(result)) + "\n",
      result.diagnostics, result.success);
}

const CommandRegistrar registrar({"tcp", "TCP four-point calibration from a TCP document", run});

}  // namespace
}  // namespace handeye::cli
