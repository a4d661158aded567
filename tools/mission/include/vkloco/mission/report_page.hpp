#pragma once
// The mission report's one HTML page (issue 10, deliverable 6): the summary, the plots
// (inline SVG) and the top view (a PNG inside the page as a data URI), so that the page
// opens anywhere without a network or the files beside it.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vkloco/io/image.hpp"

namespace vkloco::mission {

struct ReportImage {
  std::string caption;
  io::ColorImage image;
};

struct ReportPage {
  std::string title;
  std::vector<std::pair<std::string, std::string>> summary;  // name, value: one table row each
  std::vector<std::string> plots_svg;                        // svg_time_plot's documents
  std::vector<ReportImage> images;
  std::vector<std::string> files;  // the report folder's other files, linked by name
};

// The page, self-contained (UTF-8, no script, no remote resource).
std::string report_html(const ReportPage& page);

// RFC 4648 base64 (with padding).
std::string base64(std::string_view bytes);

}  // namespace vkloco::mission
