#include "experiment_svg.hpp"
#include "handeye/core/xml_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace handeye::experiment {

namespace {

constexpr double kWidth = 720, kHeight = 420;
constexpr double kLeft = 70, kRight = 170, kTop = 40, kBottom = 55;  // plot margins
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// A "nice" upper bound for an axis starting at lo.
double nice_max(double v) {
  if (!(v > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= v) return m * p;
  return 10 * p;
}

void header(std::ostringstream& o, const std::string& title, const std::string& y_label) {
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kWidth / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << xml_escape(title) << "</text>\n"
    << "<text transform=\"translate(16," << (kTop + (kHeight - kTop - kBottom) / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(y_label) << "</text>\n";
}

void y_axis(std::ostringstream& o, double y_max) {
  const double plot_h = kHeight - kTop - kBottom;
  for (int i = 0; i <= 5; ++i) {
    const double v = y_max * i / 5, y = kTop + plot_h * (1 - i / 5.0);
    o << "<line x1=\"" << kLeft << "\" x2=\"" << (kWidth - kRight) << "\" y1=\"" << y << "\" y2=\""
      << y << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << kLeft - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << number(v)
      << "</text>\n";
  }
  o << "<line x1=\"" << kLeft << "\" x2=\"" << kLeft << "\" y1=\"" << kTop << "\" y2=\""
    << (kHeight - kBottom) << "\" stroke=\"black\"/>\n"
    << "<line x1=\"" << kLeft << "\" x2=\"" << (kWidth - kRight) << "\" y1=\""
    << (kHeight - kBottom) << "\" y2=\"" << (kHeight - kBottom) << "\" stroke=\"black\"/>\n";
}

void legend(std::ostringstream& o, const std::vector<Series>& series) {
  for (std::size_t s = 0; s < series.size(); ++s) {
    const double y = kTop + 10 + 18.0 * static_cast<double>(s);
    o << "<rect x=\"" << (kWidth - kRight + 12) << "\" y=\"" << y - 9 << "\" width=\"12\" "
      << "height=\"12\" fill=\"" << kColours[s % 10] << "\"/>\n"
      << "<text x=\"" << (kWidth - kRight + 30) << "\" y=\"" << y + 1 << "\">"
      << xml_escape(series[s].name) << "</text>\n";
  }
}

}  // namespace

std::string line_chart_svg(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<Series>& series) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_top = 0;
  for (const Series& s : series) {
    for (double x : s.x) x_min = std::min(x_min, x), x_max = std::max(x_max, x);
    for (double y : s.y)
      if (std::isfinite(y)) y_top = std::max(y_top, y);
  }
  if (!(x_max > x_min)) x_min -= 1, x_max += 1;
  const double y_max = nice_max(y_top * 1.05);
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + plot_w * (x - x_min) / (x_max - x_min); };
  auto py = [&](double y) { return kTop + plot_h * (1 - y / y_max); };

  std::ostringstream o;
  header(o, title, y_label);
  y_axis(o, y_max);
  for (int i = 0; i <= 4; ++i) {
    const double x = x_min + (x_max - x_min) * i / 4;
    o << "<text x=\"" << px(x) << "\" y=\"" << (kHeight - kBottom + 16)
      << "\" text-anchor=\"middle\">" << number(x) << "</text>\n";
  }
  o << "<text x=\"" << (kLeft + plot_w / 2) << "\" y=\"" << (kHeight - 12)
    << "\" text-anchor=\"middle\">" << xml_escape(x_label) << "</text>\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    std::ostringstream points;
    for (std::size_t i = 0; i < series[s].x.size() && i < series[s].y.size(); ++i) {
      if (!std::isfinite(series[s].y[i])) continue;
      points << px(series[s].x[i]) << "," << py(series[s].y[i]) << " ";
      o << "<circle cx=\"" << px(series[s].x[i]) << "\" cy=\"" << py(series[s].y[i])
        << "\" r=\"3\" fill=\"" << kColours[s % 10] << "\"/>\n";
    }
    o << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << kColours[s % 10]
      << "\" points=\"" << points.str() << "\"/>\n";
  }
  legend(o, series);
  o << "</svg>\n";
  return o.str();
}

std::string bar_chart_svg(const std::string& title, const std::string& y_label,
                          const std::vector<std::string>& categories,
                          const std::vector<Series>& series) {
  double y_top = 0;
  for (const Series& s : series)
    for (double y : s.y)
      if (std::isfinite(y)) y_top = std::max(y_top, y);
  const double y_max = nice_max(y_top * 1.05);
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const double group_w = plot_w / std::max<std::size_t>(1, categories.size());
  const double bar_w = group_w * 0.8 / std::max<std::size_t>(1, series.size());

  std::ostringstream o;
  header(o, title, y_label);
  y_axis(o, y_max);
  for (std::size_t c = 0; c < categories.size(); ++c) {
    const double gx = kLeft + group_w * static_cast<double>(c);
    o << "<text x=\"" << gx + group_w / 2 << "\" y=\"" << (kHeight - kBottom + 16)
      << "\" text-anchor=\"middle\">" << xml_escape(categories[c]) << "</text>\n";
    for (std::size_t s = 0; s < series.size(); ++s) {
      if (c >= series[s].y.size() || !std::isfinite(series[s].y[c])) continue;
      const double v = series[s].y[c];
      const double h = plot_h * v / y_max;
      o << "<rect x=\"" << gx + group_w * 0.1 + bar_w * static_cast<double>(s) << "\" y=\""
        << (kTop + plot_h - h) << "\" width=\"" << bar_w * 0.92 << "\" height=\"" << h
        << "\" fill=\"" << kColours[s % 10] << "\"><title>" << xml_escape(series[s].name) << ": "
        << number(v) << "</title></rect>\n";
    }
  }
  legend(o, series);
  o << "</svg>\n";
  return o.str();
}

}  // namespace handeye::experiment
