// `handeye bench`: the paper's experiments on the simulator, against the ground truth, the
// Cramér-Rao bound and OpenCV's AX = XB methods (docs/bench.md). Writes docs/results.md with its
// CSV and SVG files; --summary ends the output with one JSON line of the headline numbers.
#include <charconv>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "experiment_bench.hpp"

namespace handeye::cli {

namespace {

constexpr const char* kUsage =
    "usage: handeye bench [--quick] [--summary] [--trials N] [--seed S] [--out DIR]\n"
    "  Reproduces the paper's Tables 1-5 and Figs. 7-8 on the simulated rig, with the rotation\n"
    "  and translation error of camera->end against the truth, the Cramer-Rao bound and\n"
    "  OpenCV's calibrateHandEye on the same captures.\n"
    "  --quick      few trials (finishes within two minutes), same tables\n"
    "  --summary    end with one JSON line of the headline numbers\n"
    "  --trials N   seeded trials (default 40, --quick 6; at least 2)\n"
    "  --seed S     base seed (default 1)\n"
    "  --out DIR    where results.md and results/ go (default docs)\n";

template <typename T>
bool parse_number(const std::string& text, T& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size();
}

int run_bench(const std::vector<std::string>& args) {
  experiment::BenchOptions options;
  bool summary = false, trials_given = false;
  options.command = "handeye bench";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    options.command += " " + a;
    auto value = [&](const char* name) -> const std::string* {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "handeye bench: %s needs a value\n%s", name, kUsage);
        return nullptr;
      }
      options.command += " " + args[i + 1];
      return &args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (a == "--quick") {
      options.quick = true;
    } else if (a == "--summary") {
      summary = true;
    } else if (a == "--trials") {
      const std::string* v = value("--trials");
      if (!v) return kExitInvalidInput;
      if (!parse_number(*v, options.trials) || options.trials < 2 || options.trials > 10000) {
        std::fprintf(stderr, "handeye bench: --trials: '%s' is not an integer in 2..10000\n",
                     v->c_str());
        return kExitInvalidInput;
      }
      trials_given = true;
    } else if (a == "--seed") {
      const std::string* v = value("--seed");
      if (!v) return kExitInvalidInput;
      if (!parse_number(*v, options.seed)) {
        std::fprintf(stderr, "handeye bench: --seed: '%s' is not a non-negative integer\n",
                     v->c_str());
        return kExitInvalidInput;
      }
    } else if (a == "--out") {
      const std::string* v = value("--out");
      if (!v) return kExitInvalidInput;
      if (v->empty()) {
        std::fprintf(stderr, "handeye bench: --out: empty directory\n");
        return kExitInvalidInput;
      }
      options.out = *v;
    } else {
      std::fprintf(stderr, "handeye bench: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return kExitInvalidInput;
    }
  }
  if (options.quick && !trials_given) options.trials = 6;
  if (options.quick) options.peach_trials = std::min(options.peach_trials, 3);

  const experiment::BenchReport report = experiment::run_bench(options, stderr);
  experiment::write_bench_report(report, options);
  for (const std::string& note : report.notes) std::printf("%s\n", note.c_str());
  std::printf("wrote %s (%.0f s)\n", (options.out / "results.md").string().c_str(), report.seconds);
  if (summary) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : report.summary) {
      if (std::isfinite(v))
        j[k] = v;
      else
        j[k] = nullptr;  // not measured (e.g. no peach found): null, never a fake number
    }
    std::printf("%s\n", j.dump().c_str());
  }
  return kExitOk;
}

const CommandRegistrar kRegistrar{
    {"bench", "reproduce the paper's experiments on the simulator (docs/bench.md)", run_bench}};

}  // namespace
}  // namespace handeye::cli
