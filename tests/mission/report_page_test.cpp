#include "vkloco/mission/report_page.hpp"

#include <gtest/gtest.h>

#include <string>

namespace vkloco::mission {
namespace {

TEST(ReportPage, Base64MatchesRfc4648) {
  // RFC 4648, section 10.
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(ReportPage, HoldsEverythingInsideThePage) {
  ReportPage page;
  page.title = "mission <bobbin>";
  page.summary = {{"inserted", "yes"}, {"lateral error", "1.2 cm & 0.4 deg"}};
  page.plots_svg = {"<svg xmlns=\"http://www.w3.org/2000/svg\"><rect/></svg>\n"};
  io::ColorImage image{.width = 2, .height = 1, .channels = 3, .pixels = {255, 0, 0, 0, 255, 0}};
  page.images = {{.caption = "top view", .image = image}};
  page.files = {"ticks.csv"};
  const std::string html = report_html(page);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>mission &lt;bobbin&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<td>1.2 cm &amp; 0.4 deg</td>"), std::string::npos);
  EXPECT_NE(html.find("<svg xmlns=\"http://www.w3.org/2000/svg\"><rect/></svg>"), std::string::npos);
  // A PNG's signature, \x89PNG\r\n\x1a\n, starts base64 as iVBORw0KGgo.
  EXPECT_NE(html.find("src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"ticks.csv\">"), std::string::npos);
  EXPECT_EQ(html.find("http://", html.find("</svg>")), std::string::npos) << "nothing remote";
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

}  // namespace
}  // namespace vkloco::mission
