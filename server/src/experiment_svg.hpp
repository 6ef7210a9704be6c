#pragma once
// Plain SVG line and bar charts for docs/results/ (no plotting library on the daemon's machine).
#include <string>
#include <vector>

namespace handeye::experiment {

struct Series {
  std::string name;
  std::vector<double> x;  // line charts only
  std::vector<double> y;
};

std::string line_chart_svg(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<Series>& series);

// One group of bars per category, one bar per series in each group.
std::string bar_chart_svg(const std::string& title, const std::string& y_label,
                          const std::vector<std::string>& categories,
                          const std::vector<Series>& series);

}  // namespace handeye::experiment
