#include "handeye/api/document_source.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace handeye::api {
namespace {

constexpr std::size_t kMaxDocumentBytes = 64u << 20;

}  // namespace

Parsed<std::string> read_document_source(const std::string& path_or_dash) {
  Parsed<std::string> out;
  const bool from_stdin = path_or_dash == "-";
  const std::string name = from_stdin ? "standard input" : path_or_dash;
  std::FILE* file = from_stdin ? stdin : std::fopen(path_or_dash.c_str(), "rb");
  if (file == nullptr) {
    out.errors.push_back({"", "cannot read " + name + ": " + std::strerror(errno)});
    return out;
  }
  std::string text;
  char buffer[65536];
  bool too_large = false;
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) {
    text.append(buffer, got);
    if (text.size() > kMaxDocumentBytes) {
      too_large = true;
      break;
    }
  }
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  if (!from_stdin) std::fclose(file);
  if (too_large)
    out.errors.push_back({"", "cannot read " + name + ": larger than 64 MiB"});
  else if (failed)
    out.errors.push_back({"", "cannot read " + name + ": " + std::strerror(error)});
  else
    out.value = std::move(text);
  return out;
}

}  // namespace handeye::api
