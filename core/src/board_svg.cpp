#include "handeye/core/board_svg.hpp"
#include "handeye/core/xml_text.hpp"

#include <cstdio>
#include <sstream>

namespace handeye {
namespace {

const char* colour(Ink ink) {
  return ink == Ink::dark ? "#000000" : "#ffffff";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

std::string board_svg(const BoardLayout& layout) {
  const BoardSpec& s = layout.spec;
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\""
    << num(layout.page.width_mm) << "mm\" height=\"" << num(layout.page.height_mm)
    << "mm\" viewBox=\"0 0 " << num(layout.page.width_mm) << " " << num(layout.page.height_mm)
    << "\">\n"
    << "<desc>handeye calibration board: " << s.rows << " x " << s.cols << " circles, spacing "
    << num(s.spacing_mm) << " mm, circle " << num(s.circle_diameter_mm) << " mm, origin "
    << num(s.origin_diameter_mm) << " mm, " << to_string(s.polarity)
    << ". Print at 100 % (no fit-to-page) and check the ruler.</desc>\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << num(layout.page.width_mm) << "\" height=\""
    << num(layout.page.height_mm) << "\" fill=\"" << colour(layout.background) << "\"/>\n";
  o << "<g id=\"circles\">\n";
  for (const DrawnCircle& c : layout.circles)
    o << "<circle id=\"circle-" << c.index << "\" cx=\"" << num(c.center_mm.x()) << "\" cy=\""
      << num(c.center_mm.y()) << "\" r=\"" << num(c.diameter_mm / 2.0) << "\" fill=\""
      << colour(c.ink) << "\"/>\n";
  o << "</g>\n<g id=\"lines\" stroke-linecap=\"butt\">\n";
  for (const DrawnLine& l : layout.lines)
    o << "<line x1=\"" << num(l.from_mm.x()) << "\" y1=\"" << num(l.from_mm.y()) << "\" x2=\""
      << num(l.to_mm.x()) << "\" y2=\"" << num(l.to_mm.y()) << "\" stroke=\"" << colour(l.ink)
      << "\" stroke-width=\"" << num(l.width_mm) << "\"/>\n";
  o << "</g>\n<g id=\"labels\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  for (const DrawnText& t : layout.texts)
    o << "<text x=\"" << num(t.baseline_left_mm.x()) << "\" y=\"" << num(t.baseline_left_mm.y())
      << "\" font-size=\"" << num(t.height_mm) << "\" fill=\"" << colour(t.ink) << "\">"
      << xml_escape(t.text) << "</text>\n";
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace handeye
