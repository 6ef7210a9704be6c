#include "handeye/core/board_pdf.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace handeye {
namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;
// Control-point distance of a quarter circle drawn as one cubic Bézier, 4/3·(√2 − 1).
constexpr double kBezierCircle = 0.5522847498307936;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
  return buf;
}

const char* gray(Ink ink) {
  return ink == Ink::dark ? "0" : "1";
}

std::string pdf_string(const std::string& s) {
  std::string out = "(";
  for (char c : s) {
    if (c == '(' || c == ')' || c == '\\') out += '\\';
    out += c;
  }
  return out + ")";
}

}  // namespace

std::string board_pdf(const BoardLayout& layout) {
  const double w = layout.page.width_mm, h = layout.page.height_mm;
  std::ostringstream c;
  // Page millimetres with y down: scale to points and flip once, here.
  c << num(kPointsPerMm) << " 0 0 " << num(-kPointsPerMm) << " 0 " << num(h * kPointsPerMm)
    << " cm\n";
  c << gray(layout.background) << " g 0 0 " << num(w) << " " << num(h) << " re f\n";
  for (const DrawnCircle& d : layout.circles) {
    const double x = d.center_mm.x(), y = d.center_mm.y(), r = d.diameter_mm / 2.0;
    const double k = kBezierCircle * r;
    c << "% circle " << d.index << "\n" << gray(d.ink) << " g\n";
    c << num(x + r) << " " << num(y) << " m\n";
    c << num(x + r) << " " << num(y + k) << " " << num(x + k) << " " << num(y + r) << " " << num(x)
      << " " << num(y + r) << " c\n";
    c << num(x - k) << " " << num(y + r) << " " << num(x - r) << " " << num(y + k) << " "
      << num(x - r) << " " << num(y) << " c\n";
    c << num(x - r) << " " << num(y - k) << " " << num(x - k) << " " << num(y - r) << " " << num(x)
      << " " << num(y - r) << " c\n";
    c << num(x + k) << " " << num(y - r) << " " << num(x + r) << " " << num(y - k) << " "
      << num(x + r) << " " << num(y) << " c\nf\n";
  }
  c << "0 J\n";
  for (const DrawnLine& l : layout.lines)
    c << gray(l.ink) << " G " << num(l.width_mm) << " w " << num(l.from_mm.x()) << " "
      << num(l.from_mm.y()) << " m " << num(l.to_mm.x()) << " " << num(l.to_mm.y()) << " l S\n";
  for (const DrawnText& t : layout.texts)
    // The text matrix flips y back so glyphs stand upright in the y-down page frame.
    c << "BT " << gray(t.ink) << " g /F1 " << num(t.height_mm) << " Tf 1 0 0 -1 "
      << num(t.baseline_left_mm.x()) << " " << num(t.baseline_left_mm.y()) << " Tm "
      << pdf_string(t.text) << " Tj ET\n";
  const std::string content = c.str();

  std::vector<std::string> objects = {
      "<< /Type /Catalog /Pages 2 0 R >>",
      "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
      "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + num(w * kPointsPerMm) + " " +
          num(h * kPointsPerMm) + "] /Resources << /Font << /F1 5 0 R >> >> /Contents 4 0 R >>",
      "<< /Length " + std::to_string(content.size()) + " >>\nstream\n" + content + "endstream",
      "<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica /Encoding /WinAnsiEncoding >>",
  };
  std::string pdf = "%PDF-1.4\n%\xE2\xE3\xCF\xD3\n";
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    offsets.push_back(pdf.size());
    pdf += std::to_string(i + 1) + " 0 obj\n" + objects[i] + "\nendobj\n";
  }
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(objects.size() + 1) + "\n0000000000 65535 f \n";
  for (std::size_t off : offsets) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%010zu 00000 n \n", off);
    pdf += buf;
  }
  pdf += "trailer\n<< /Size " + std::to_string(objects.size() + 1) +
         " /Root 1 0 R >>\nstartxref\n" + std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

}  // namespace handeye
