// `handeye board [--spec FILE] --out board.svg|board.pdf|board.png [--dpi N]`: the printable,
// true-scale calibration board of section 3.1.
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "command.hpp"
#include "handeye/api/board_document.hpp"
#include "handeye/core/board_layout.hpp"
#include "handeye/core/board_pdf.hpp"
#include "handeye/core/board_raster.hpp"
#include "handeye/core/board_svg.hpp"

namespace handeye::cli {
namespace {

constexpr const char* kUsage =
    "usage: handeye board [--spec FILE] --out board.svg|board.pdf|board.png [--dpi N]\n"
    "  --spec FILE  board document (docs/vision.md); default: 4 x 5, 50 mm, A4\n"
    "  --out FILE   format from the extension: .svg, .pdf (vector) or .png\n"
    "  --dpi N      PNG resolution (default 300)\n"
    "Print at 100 % (no fit-to-page) and check the 100 mm ruler.\n";

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

int board(const std::vector<std::string>& args) {
  std::string spec_path, out_path;
  double dpi = 300;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--help" || args[i] == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (args[i] == "--spec" && has_value) {
      spec_path = args[++i];
    } else if (args[i] == "--out" && has_value) {
      out_path = args[++i];
    } else if (args[i] == "--dpi" && has_value) {
      try {
        std::size_t used = 0;
        dpi = std::stod(args[++i], &used);
        if (used != args[i].size()) throw std::invalid_argument("");
      } catch (const std::exception&) {
        std::fprintf(stderr, "handeye board: --dpi: '%s' is not a number\n", args[i].c_str());
        return kExitInvalidInput;
      }
    } else {
      std::fprintf(stderr, "handeye board: unknown or incomplete argument '%s'\n%s",
                   args[i].c_str(), kUsage);
      return kExitInvalidInput;
    }
  }
  if (out_path.empty()) {
    std::fprintf(stderr, "handeye board: --out: required\n%s", kUsage);
    return kExitInvalidInput;
  }
  BoardSpec spec;
  if (!spec_path.empty()) {
    std::ifstream in(spec_path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "handeye board: --spec: cannot read %s\n", spec_path.c_str());
      return kExitInvalidInput;
    }
    std::ostringstream text;
    text << in.rdbuf();
    const auto parsed = api::parse_board_document_text(text.str());
    if (!parsed.ok()) {
      std::fprintf(stderr, "handeye board: --spec %s:\n%s\n", spec_path.c_str(),
                   api::format_errors(parsed.errors).c_str());
      return kExitInvalidInput;
    }
    spec = *parsed.value;
  }
  try {
    const BoardLayout layout = layout_board(spec);
    if (ends_with(out_path, ".png")) {
      if (!cv::imwrite(out_path, rasterize_board(layout, dpi))) {
        std::fprintf(stderr, "handeye board: --out: cannot write %s\n", out_path.c_str());
        return kExitFailure;
      }
    } else if (ends_with(out_path, ".svg") || ends_with(out_path, ".pdf")) {
      const std::string body = ends_with(out_path, ".svg") ? board_svg(layout) : board_pdf(layout);
      std::ofstream out(out_path, std::ios::binary);
      out << body;
      if (!out) {
        std::fprintf(stderr, "handeye board: --out: cannot write %s\n", out_path.c_str());
        return kExitFailure;
      }
    } else {
      std::fprintf(stderr, "handeye board: --out: '%s' must end in .svg, .pdf or .png\n",
                   out_path.c_str());
      return kExitInvalidInput;
    }
    std::printf("wrote %s: %d x %d circles on %.1f x %.1f mm\n", out_path.c_str(), spec.rows,
                spec.cols, layout.page.width_mm, layout.page.height_mm);
    return kExitOk;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "handeye board: %s\n", e.what());
    return kExitInvalidInput;
  }
}

const CommandRegistrar registrar({"board", "write the printable calibration board (SVG, PDF, PNG)",
                                  board});

}  // namespace
}  // namespace handeye::cli
