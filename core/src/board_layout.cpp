#include "handeye/core/board_layout.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace handeye {
namespace {

// Cross arms span this fraction of the circle diameter: the "×" stays inside the disc, so the
// disc remains one connected blob and its outline stays a clean ellipse for the detector.
constexpr double kCrossSpan = 0.7;
constexpr double kRulerLengthMm = 100.0;
constexpr double kRulerStripMm = 12.0;    // ticks (5 mm) + labels
constexpr double kPrinterMarginMm = 5.0;  // most printers cannot print closer to the edge
constexpr double kClearanceMm = 3.0;      // ruler to circle edge

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string format_mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

PageSize parse_page_size(const std::string& page) {
  const std::string p = lower(page);
  if (p == "a3") return {297.0, 420.0};
  if (p == "a4") return {210.0, 297.0};
  if (p == "a5") return {148.0, 210.0};
  if (p == "letter") return {215.9, 279.4};
  if (p == "legal") return {215.9, 355.6};
  double w = 0, h = 0;
  char tail[8] = {0};
  if (std::sscanf(p.c_str(), "%lfx%lf%7s", &w, &h, tail) == 3 && std::string(tail) == "mm" &&
      std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0 && w <= 5000 && h <= 5000)
    return {w, h};
  throw std::invalid_argument("page: '" + page +
                              "' is not a page size (A3, A4, A5, Letter, Legal or <w>x<h>mm)");
}

BoardLayout layout_board(const BoardSpec& spec) {
  const std::vector<std::string> errors = spec.validate();
  if (!errors.empty()) throw std::invalid_argument(errors.front());

  BoardLayout layout;
  layout.spec = spec;
  const PageSize paper = parse_page_size(spec.page);
  const Eigen::Vector2d lo = spec.extent_min(), hi = spec.extent_max();
  const Eigen::Vector2d extent = hi - lo;
  // Orient the paper like the board; fall back to the other orientation if only that fits.
  const bool board_landscape = extent.x() >= extent.y();
  PageSize page = board_landscape ? PageSize{std::max(paper.width_mm, paper.height_mm),
                                             std::min(paper.width_mm, paper.height_mm)}
                                  : PageSize{std::min(paper.width_mm, paper.height_mm),
                                             std::max(paper.width_mm, paper.height_mm)};
  auto fits = [&](const PageSize& s) {
    return extent.x() <= s.width_mm + 1e-9 && extent.y() <= s.height_mm + 1e-9;
  };
  if (!fits(page)) std::swap(page.width_mm, page.height_mm);
  if (!fits(page)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "page: the board needs %.1f x %.1f mm (grid, circles and margin_mm) and does not "
                  "fit %s (%.1f x %.1f mm) in either orientation",
                  extent.x(), extent.y(), spec.page.c_str(), paper.width_mm, paper.height_mm);
    throw std::invalid_argument(buf);
  }
  layout.page = page;
  layout.board_origin_mm = Eigen::Vector2d((page.width_mm - extent.x()) / 2.0 - lo.x(),
                                           (page.height_mm - extent.y()) / 2.0 - lo.y());
  const bool dark_on_light = spec.polarity == BoardPolarity::dark_on_light;
  layout.background = dark_on_light ? Ink::light : Ink::dark;
  const Ink fg = dark_on_light ? Ink::dark : Ink::light;
  const Ink bg = layout.background;

  const double label_height = std::clamp(spec.circle_diameter_mm * 0.16, 2.5, 6.0);
  for (int k = 0; k < spec.circle_count(); ++k) {
    const Eigen::Vector3d c3 = spec.circle_center(k);
    const Eigen::Vector2d c = layout.board_origin_mm + Eigen::Vector2d(c3.x(), c3.y());
    const double d = spec.circle_diameter(k);
    layout.circles.push_back({k, c, d, fg});
    if (spec.cross) {
      const double h = kCrossSpan * d / 2.0 / std::sqrt(2.0);
      layout.lines.push_back(
          {c + Eigen::Vector2d(-h, -h), c + Eigen::Vector2d(h, h), spec.cross_line_width_mm, bg});
      layout.lines.push_back(
          {c + Eigen::Vector2d(-h, h), c + Eigen::Vector2d(h, -h), spec.cross_line_width_mm, bg});
    }
    // The index number sits above-right of its circle, in the gap to the diagonal neighbour.
    const double off = d / 2.0 / std::sqrt(2.0) + 0.8;
    layout.texts.push_back({c + Eigen::Vector2d(off, -off), label_height, std::to_string(k), fg});
  }

  // Ruler: the widest free strip between the page edge (minus the printer margin) and the circles.
  const double r_max = std::max(spec.origin_diameter_mm, spec.circle_diameter_mm) / 2.0;
  const Eigen::Vector2d circles_lo = layout.board_origin_mm + Eigen::Vector2d(-r_max, -r_max);
  const Eigen::Vector2d circles_hi =
      layout.board_origin_mm + Eigen::Vector2d((spec.cols - 1) * spec.spacing_mm + r_max,
                                               (spec.rows - 1) * spec.spacing_mm + r_max);
  const double side_strip = circles_lo.x() - kPrinterMarginMm - kClearanceMm;
  const double bottom_strip = page.height_mm - circles_hi.y() - kPrinterMarginMm - kClearanceMm;
  const Ink ink = fg;
  const double tick_w = 0.2;
  if (bottom_strip >= kRulerStripMm && page.width_mm - 2 * kPrinterMarginMm >= kRulerLengthMm) {
    // Horizontal, ticks hanging from a base line, under the grid.
    const double y = circles_hi.y() + kClearanceMm + 1.0;
    const double x0 = (page.width_mm - kRulerLengthMm) / 2.0;
    layout.lines.push_back({{x0, y}, {x0 + kRulerLengthMm, y}, tick_w, ink});
    for (int mm = 0; mm <= kRulerLengthMm; ++mm) {
      const double len = mm % 10 == 0 ? 5.0 : (mm % 5 == 0 ? 3.5 : 2.0);
      layout.lines.push_back({{x0 + mm, y}, {x0 + mm, y + len}, tick_w, ink});
      if (mm % 50 == 0)
        layout.texts.push_back({{x0 + mm + 0.6, y + 5.0 + 3.0}, 3.0, format_mm(mm) + " mm", ink});
    }
    layout.ruler_length_mm = kRulerLengthMm;
  } else if (side_strip >= kRulerStripMm &&
             page.height_mm - 2 * kPrinterMarginMm >= kRulerLengthMm) {
    // Vertical, in the left strip, ticks pointing right toward the grid.
    const double x = circles_lo.x() - kClearanceMm - kRulerStripMm;
    const double y0 = (page.height_mm - kRulerLengthMm) / 2.0;
    layout.lines.push_back({{x, y0}, {x, y0 + kRulerLengthMm}, tick_w, ink});
    for (int mm = 0; mm <= kRulerLengthMm; ++mm) {
      const double len = mm % 10 == 0 ? 5.0 : (mm % 5 == 0 ? 3.5 : 2.0);
      layout.lines.push_back({{x, y0 + mm}, {x + len, y0 + mm}, tick_w, ink});
      if (mm % 50 == 0) layout.texts.push_back({{x + 5.8, y0 + mm + 1.0}, 3.0, format_mm(mm), ink});
    }
    layout.texts.push_back({{x + 5.8, y0 + kRulerLengthMm / 2.0 + 12.0}, 3.0, "mm", ink});
    layout.ruler_length_mm = kRulerLengthMm;
  }
  return layout;
}

}  // namespace handeye
