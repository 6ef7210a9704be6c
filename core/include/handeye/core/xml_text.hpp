#pragma once
#include <string>
#include <string_view>

namespace handeye {

// Text for an SVG/XML element body or attribute value: the three characters XML reserves there.
inline std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace handeye
