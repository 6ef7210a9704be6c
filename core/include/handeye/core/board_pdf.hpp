#pragma once
// A one-page PDF 1.4 of a board layout at true scale, written by hand: circles as four cubic
// Bézier arcs, lines as stroked paths, text in the standard Type1 font Helvetica (no embedding).
// The content stream is left uncompressed so the file can be checked with a text editor.
#include <string>

#include "handeye/core/board_layout.hpp"

namespace handeye {

std::string board_pdf(const BoardLayout& layout);

}  // namespace handeye
