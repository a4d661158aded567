#include "vkloco/mission/report_page.hpp"

#include <array>
#include <sstream>

#include "vkloco/plot/svg_plot.hpp"

namespace vkloco::mission {

using plot::xml_escaped;

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      group = (group << 8) | (k < n ? std::uint8_t(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? kAlphabet[(group >> (18 - 6 * k)) & 0x3f] : '=';
    }
  }
  return out;
}

std::string report_html(const ReportPage& page) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << xml_escaped(page.title)
       << "</title>\n<style>\nbody { font-family: sans-serif; margin: 2em; }\n"
          "table { border-collapse: collapse; }\ntd, th { border: 1px solid #ccc; padding: 0.2em 0.6em; "
          "text-align: left; }\nfigure { margin: 1em 0; }\n</style>\n</head>\n<body>\n<h1>"
       << xml_escaped(page.title) << "</h1>\n<table id=\"summary\">\n";
  for (const auto& [name, value] : page.summary) {
    html << "<tr><th>" << xml_escaped(name) << "</th><td>" << xml_escaped(value) << "</td></tr>\n";
  }
  html << "</table>\n";
  for (const std::string& svg : page.plots_svg) html << "<figure class=\"plot\">\n" << svg << "</figure>\n";
  for (const ReportImage& image : page.images) {
    html << "<figure class=\"image\"><img alt=\"" << xml_escaped(image.caption) << "\" src=\"data:image/png;base64,"
         << base64(io::encode_color_png(image.image)) << "\"><figcaption>" << xml_escaped(image.caption)
         << "</figcaption></figure>\n";
  }
  if (!page.files.empty()) {
    html << "<h2>Files</h2>\n<ul>\n";
    for (const std::string& file : page.files) {
      html << "<li><a href=\"" << xml_escaped(file) << "\">" << xml_escaped(file) << "</a></li>\n";
    }
    html << "</ul>\n";
  }
  html << "</body>\n</html>\n";
  return html.str();
}

}  // namespace vkloco::mission
