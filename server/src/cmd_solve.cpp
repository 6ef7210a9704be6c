// `handeye solve FILE|-`: problem document in, result document (or a report, or a comparison
// of every method) out.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "cli_input.hpp"
#include "cli_output.hpp"
#include "command.hpp"
#include "handeye/api/problem_document.hpp"
#include "handeye/api/result_document.hpp"
#include "handeye/api/solver_options_document.hpp"
#include "handeye/core/hand_eye_solver.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kUsage =
    "usage: handeye solve FILE|- [--method M] [--compare | --report]\n"
    "\n"
    "Solves the hand-eye problem document FILE (\"-\": standard input) and prints the result\n"
    "document as JSON on standard output (docs/documents.md).\n"
    "\n"
    "  --method M   solve with method M instead of the document's solver.method\n"
    "  --compare    solve with every method and print a table: mean |e|, RMS, iterations,\n"
    "               suspect touch points, and the difference to the robust result\n"
    "  --report     print the readable text report instead of JSON\n"
    "\n"
    "Exit 0 on success; 2 on invalid input (unreadable file, bad JSON, a field error, or a\n"
    "problem the solver rejects), with the reasons on standard error.\n";

std::string suspects_text(const std::vector<int>& suspects) {
  if (suspects.empty()) return "-";
  std::string text;
  for (int s : suspects) text += (text.empty() ? "" : ",") + std::to_string(s);
  return text;
}

const Diagnostic* first_error(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics)
    if (d.severity == Severity::error) return &d;
  return nullptr;
}

int compare_methods(const api::ProblemDocument& doc) {
  SolverOptions options = doc.options;
  options.method = SolverMethod::robust;
  const HandEyeResult robust = solve(options, doc.problem);
  if (!robust.success) {
    print_diagnostics("solve", robust.diagnostics, Severity::error);
    return kExitInvalidInput;
  }
  const std::string unit(to_string(doc.problem.format.units.length));
  std::printf("%-11s %10s %10s %6s %-10s %12s %10s\n", "method", ("e_mean/" + unit).c_str(),
              ("rms/" + unit).c_str(), "iter", "suspects", ("dt/" + unit).c_str(), "drot/deg");
  for (SolverMethod m : kAllSolverMethods) {
    const std::string name(to_string(m));
    options.method = m;
    const HandEyeResult r = m == SolverMethod::robust ? robust : solve(options, doc.problem);
    if (!r.success) {
      const Diagnostic* e = first_error(r.diagnostics);
      std::printf("%-11s failed: %s\n", name.c_str(), e ? e->code.c_str() : "unknown");
      continue;
    }
    const double dt = (r.camera_to_end.translation() - robust.camera_to_end.translation()).norm();
    const double drot =
        rotation_angle_between(r.camera_to_end.linear(), robust.camera_to_end.linear()) * 180.0 /
        std::numbers::pi;
    std::printf("%-11s %10.4f %10.4f %6d %-10s %12.4f %10.4f\n", name.c_str(), r.mean_abs_error,
                r.rms_error, r.iterations, suspects_text(r.suspect_touch_points).c_str(), dt, drot);
  }
  return kExitOk;
}

int run(const std::vector<std::string>& args) {
  std::string path, method;
  bool compare = false, text_report = false;
  const auto option = [&](const std::vector<std::string>& a, std::size_t& i) {
    if (a[i] == "--method") {
      if (i + 1 >= a.size()) {
        std::fprintf(stderr, "handeye solve: --method needs a value: one of %s\n",
                     api::solver_method_names().c_str());
        return OptionOutcome::invalid;
      }
      method = a[++i];
    } else if (a[i] == "--compare") {
      compare = true;
    } else if (a[i] == "--report") {
      text_report = true;
    } else {
      return OptionOutcome::unknown;
    }
    return OptionOutcome::taken;
  };
  if (const std::optional<int> done =
          parse_document_arguments(args, {"solve", "problem document", kUsage}, option, path))
    return *done;
  if (compare && text_report) {
    std::fprintf(stderr, "handeye solve: --compare and --report exclude each other\n");
    return kExitInvalidInput;
  }
  const std::string source = path == "-" ? "<stdin>" : path;
  const std::optional<std::string> text = read_source("solve", path);
  if (!text) return kExitInvalidInput;
  api::Parsed<api::ProblemDocument> doc = api::parse_problem_document_text(*text);
  if (!doc.ok()) {
    print_document_errors("solve", source, doc.errors);
    return kExitInvalidInput;
  }
  if (!method.empty()) {
    const std::optional<SolverMethod> m = parse_solver_method(method);
    if (!m) {
      std::fprintf(stderr, "handeye solve: --method: unknown method \"%s\"; one of %s\n",
                   method.c_str(), api::solver_method_names().c_str());
      return kExitInvalidInput;
    }
    doc.value->options.method = *m;
  }
  if (compare) return compare_methods(*doc.value);

  const HandEyeResult result = solve(doc.value->options, doc.value->problem);
  return print_solve_outcome("solve",
                             text_report
                                 ? report(result)
                                 : api::to_pretty_text(api::result_document_to_json(result)) + "\n",
                             result.diagnostics, result.success);
}

const CommandRegistrar registrar({"solve", "solve a hand-eye problem document", run});

}  // namespace
}  // namespace handeye::cli
