#include "cli_input.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "command.hpp"

#include "handeye/api/board_document.hpp"
#include "handeye/api/localization_document.hpp"

namespace handeye::cli {

std::string read_text(const std::string& path, const char* option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(std::string(option) + ": cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

api::Json read_json(const std::string& path, const char* option) {
  api::Parsed<api::Json> j = api::parse_json_text(read_text(path, option));
  if (!j.ok())
    throw InputError(std::string(option) + " " + path + ": " + api::format_errors(j.errors));
  return *j.value;
}

CameraModel read_intrinsics(const std::string& path, const char* option) {
  const api::Parsed<CameraModel> parsed = api::parse_intrinsics_document(read_json(path, option));
  if (!parsed.ok())
    throw InputError(std::string(option) + " " + path + ": " + api::format_errors(parsed.errors));
  return *parsed.value;
}

BoardSpec read_board_spec(const std::string& path, const char* option) {
  const auto parsed = api::parse_board_document_text(read_text(path, option));
  if (!parsed.ok())
    throw InputError(std::string(option) + " " + path + ":\n" + api::format_errors(parsed.errors));
  return *parsed.value;
}

std::vector<double> parse_number_list(const std::string& text, const char* option) {
  std::vector<double> values;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(std::string(option) + ": '" + item + "' is not a number");
    }
  }
  return values;
}

std::optional<int> parse_document_arguments(const std::vector<std::string>& args,
                                            const DocumentCommand& command,
                                            const OptionHandler& option, std::string& path) {
  bool have_path = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(command.usage, stdout);
      return kExitOk;
    }
    if (a.size() > 1 && a[0] == '-') {
      switch (option(args, i)) {
        case OptionOutcome::taken:
          continue;
        case OptionOutcome::invalid:
          return kExitInvalidInput;
        case OptionOutcome::unknown:
          std::fprintf(stderr, "handeye %s: unknown option '%s'\n\n%s", command.name, a.c_str(),
                       command.usage);
          return kExitInvalidInput;
      }
    }
    if (have_path) {
      std::fprintf(stderr, "handeye %s: one %s at a time, got '%s' and '%s'\n", command.name,
                   command.document, path.c_str(), a.c_str());
      return kExitInvalidInput;
    }
    path = a;
    have_path = true;
  }
  if (!have_path) {
    std::fprintf(stderr, "handeye %s: which %s? (FILE, or - for stdin)\n\n%s", command.name,
                 command.document, command.usage);
    return kExitInvalidInput;
  }
  return std::nullopt;
}

}  // namespace handeye::cli
