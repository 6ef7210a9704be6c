#pragma once
// The inputs of the offline commands: whole files, JSON documents, camera intrinsics,
// comma-separated numbers (detect, localize; every failure is an InputError naming the option and
// the reason; the commands print it and exit 2), and the argument loop of the commands that read
// one document (solve, tcp).
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "handeye/api/json_text.hpp"
#include "handeye/core/board.hpp"
#include "handeye/core/camera_model.hpp"

namespace handeye::cli {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string read_text(const std::string& path, const char* option);
// Strict JSON (api/json_text.hpp): syntax errors and repeated keys name their place.
api::Json read_json(const std::string& path, const char* option);
// The frame store's intrinsics.json: {"width", "height", "fx", "fy", "cx", "cy", optional
// "k1", "k2", "p1", "p2", "k3"} (api/localization_document.hpp).
CameraModel read_intrinsics(const std::string& path, const char* option);
// A board spec document (api/board_document.hpp); every field error is listed.
BoardSpec read_board_spec(const std::string& path, const char* option);
// "1,2.5,-3" -> {1, 2.5, -3}.
std::vector<double> parse_number_list(const std::string& text, const char* option);

// A command that reads one document, FILE or "-" (standard input).
struct DocumentCommand {
  const char* name;      // "solve": messages start "handeye solve: "
  const char* document;  // "problem document": "which problem document?"
  const char* usage;     // printed for --help (stdout) and after an unknown option or no path
};
// A command's own option at args[i]: `taken` (the handler may advance i past a value), `unknown`
// (not one of its options), or `invalid` (the handler printed why on stderr).
enum class OptionOutcome { taken, unknown, invalid };
using OptionHandler =
    std::function<OptionOutcome(const std::vector<std::string>& args, std::size_t& i)>;
// The argument loop: --help/-h, the command's options (any other argument starting with '-' and
// longer than "-"), and exactly one path. Returns the exit code when the command is done (help
// printed: 0; bad arguments: 2, the reason on stderr); otherwise nothing, with `path` set.
std::optional<int> parse_document_arguments(const std::vector<std::string>& args,
                                            const DocumentCommand& command,
                                            const OptionHandler& option, std::string& path);

}  // namespace handeye::cli
