#include <pcl/symmatch/visualization/svg_plot.h>

#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

using namespace pcl::symmatch;

namespace {

std::size_t
count (const std::string& text, const std::string& what)
{
  std::size_t n = 0;
  for (std::size_t at = text.find (what); at != std::string::npos; at = text.find (what, at + 1))
    ++n;
  return n;
}

}  // namespace

TEST (SvgPlot, DrawsEveryCurveInsideTheCanvasWithItsLegend)
{
  SvgPlot plot ("accuracy", "error", "fraction");
  plot.addCurve ("fpfh", {0.0, 0.1, 0.2}, {0.0, 0.5, 0.9});
  plot.addCurve ("a<b & \"c\"", {0.0, 0.2}, {0.2, 1.0});
  const std::string svg = plot.toString ();
  EXPECT_EQ (svg.rfind ("<?xml", 0), 0u);
  EXPECT_NE (svg.find ("</svg>"), std::string::npos);
  EXPECT_EQ (count (svg, "<polyline"), 2u);
  EXPECT_NE (svg.find ("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_EQ (svg.find ("a<b"), std::string::npos);
  // Every plotted coordinate lies on the 720 x 480 canvas.
  const std::regex pair ("(-?[0-9.e+-]+),(-?[0-9.e+-]+)");
  std::size_t points = 0;
  for (std::size_t at = svg.find ("points=\""); at != std::string::npos; at = svg.find ("points=\"", at + 1)) {
    const std::string list = svg.substr (at + 8, svg.find ('"', at + 8) - at - 8);
    for (std::sregex_iterator it (list.begin (), list.end (), pair), end; it != end; ++it, ++points) {
      const double x = std::stod ((*it)[1]), y = std::stod ((*it)[2]);
      EXPECT_GE (x, 0.0);
      EXPECT_LE (x, 720.0);
      EXPECT_GE (y, 0.0);
      EXPECT_LE (y, 480.0);
    }
  }
  EXPECT_EQ (points, 5u);
}

TEST (SvgPlot, SkipsNonFinitePointsAndSurvivesDegenerateData)
{
  SvgPlot plot ("t", "x", "y");
  plot.addCurve ("c", {0.0, std::nan (""), 1.0}, {1.0, 2.0, std::numeric_limits<double>::infinity ()});
  plot.addCurve ("empty", {}, {});
  const std::string svg = plot.toString ();
  EXPECT_EQ (svg.find ("nan"), std::string::npos);
  EXPECT_EQ (svg.find ("inf"), std::string::npos);
  EXPECT_EQ (count (svg, "<polyline"), 2u);
}

TEST (SvgPlot, SavesAtomicallyAndReportsUnwritablePaths)
{
  test::TemporaryDirectory directory ("test_svg_plot");
  SvgPlot plot ("t", "x", "y");
  plot.setYRange (0.0, 1.0);
  plot.addCurve ("c", {0.0, 1.0}, {0.0, 2.0});  // clamped to the fixed range
  std::string error;
  const std::string path = directory.path () + "/plot.svg";
  ASSERT_TRUE (plot.save (path, error)) << error;
  std::ifstream in (path);
  std::stringstream text;
  text << in.rdbuf ();
  EXPECT_EQ (text.str (), plot.toString ());
  EXPECT_FALSE (directory.hasTemporaryFiles ());
  EXPECT_FALSE (plot.save (directory.path () + "/missing/plot.svg", error));
  EXPECT_FALSE (error.empty ());
}
