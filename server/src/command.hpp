#pragma once
// `handeye <command> [args]`: every subcommand lives in its own cmd_<name>.cpp and registers
// itself here, so adding one touches no other file.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace handeye::cli {

// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;       // the command ran but the work failed
inline constexpr int kExitInvalidInput = 2;  // bad arguments or input, message on stderr

struct Command {
  std::string name;
  std::string summary;                                           // one line for `handeye --help`
  std::function<int(const std::vector<std::string>& args)> run;  // args after the name
};

std::vector<Command>& commands();

struct CommandRegistrar {
  explicit CommandRegistrar(Command command);
};

}  // namespace handeye::cli
