#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "command.hpp"

namespace handeye::cli {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(Command command) {
  commands().push_back(std::move(command));
}

namespace {

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: handeye <command> [options]\n\ncommands:\n");
  std::vector<Command> sorted = commands();
  std::sort(sorted.begin(), sorted.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  for (const Command& c : sorted)
    std::fprintf(out, "  %-10s %s\n", c.name.c_str(), c.summary.c_str());
  std::fprintf(out, "\n`handeye <command> --help` describes one command.\n");
}

}  // namespace
}  // namespace handeye::cli

int main(int argc, char** argv) {
  using namespace handeye::cli;
  if (argc < 2) {
    print_usage(stderr);
    return kExitInvalidInput;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return kExitOk;
  }
  if (name == "--version") {
    std::printf("handeye %s\n", HANDEYE_VERSION);
    return kExitOk;
  }
  for (const Command& c : commands()) {
    if (c.name != name) continue;
    try {
      return c.run(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "handeye %s: %s\n", name.c_str(), e.what());
      return kExitFailure;
    }
  }
  std::fprintf(stderr, "handeye: unknown command '%s'\n\n", name.c_str());
  print_usage(stderr);
  return kExitInvalidInput;
}
