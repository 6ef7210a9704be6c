#pragma once
// Runs a shell command for a test: its standard output, and its exit status (-1 when it did not
// exit normally, e.g. killed by a signal).
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace handeye::test {

inline std::string run_command(const std::string& command, int& status) {
  std::string out;
  status = -1;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int rc = ::pclose(pipe);
  status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

}  // namespace handeye::test
