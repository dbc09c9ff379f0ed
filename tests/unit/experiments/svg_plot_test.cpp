#include "tauex/experiments/svg_plot.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::experiments {
namespace {

namespace pt = boost::property_tree;

/// Parses the document (throws on malformed XML) and counts the elements named `tag` anywhere.
int countElements(const pt::ptree& tree, const std::string& tag) {
  int n = 0;
  for (const auto& child : tree) {
    if (child.first == tag) ++n;
    n += countElements(child.second, tag);
  }
  return n;
}

pt::ptree parse(const std::string& svg) {
  std::istringstream in(svg);
  pt::ptree tree;
  pt::read_xml(in, tree);
  return tree;
}

TEST(NiceTicks, OneTwoFiveSteps) {
  EXPECT_EQ(niceTicks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const std::vector<double> t = niceTicks(0.2, 1.8, 8);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  EXPECT_GE(t.front(), 0.2 - 1e-12);
  EXPECT_LE(t.back(), 1.8 + 1e-12);
  const std::vector<double> big = niceTicks(0, 3000, 6);
  EXPECT_NEAR(big[1] - big[0], 500, 1e-9);
}

TEST(SvgPlot, WellFormedWithAxesSeriesAndLegend) {
  PlotSeries a{"ISTA <m=5>", {0.2, 0.4, 0.6}, {0.99, 0.98, 0.97}};
  PlotSeries b =
      PlotSeries{"ED & co", {0.2, 0.4, 0.6}, {0.5, std::numeric_limits<double>::quiet_NaN(), 0.7}};
  b.style = PlotSeries::Style::kScatter;
  PlotSeries tree{"", {0, 1, 1, 2}, {0, 1, 1, 0}};
  tree.style = PlotSeries::Style::kSegments;
  PlotOptions o;
  o.title = "rho vs speed";
  o.x_label = "speed [rad/s]";
  o.y_label = "rho";
  o.notes = {"energy 12.5"};
  const std::string svg = svgPlot({a, b, tree}, o);
  const pt::ptree doc = parse(svg);
  ASSERT_EQ(doc.count("svg"), 1u);
  const pt::ptree& root = doc.get_child("svg");
  EXPECT_EQ(root.get<std::string>("<xmlattr>.xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(root.get<int>("<xmlattr>.width"), 640);
  // markers: 3 for a, 2 finite for b, none for the segments
  EXPECT_EQ(countElements(root, "circle"), 5);
  // one polyline (a), one segment path (tree)
  EXPECT_EQ(countElements(root, "path"), 2);
  EXPECT_NE(svg.find("ISTA &lt;m=5&gt;"), std::string::npos);
  EXPECT_NE(svg.find("ED &amp; co"), std::string::npos);
  EXPECT_NE(svg.find(">rho vs speed<"), std::string::npos);
  EXPECT_NE(svg.find(">speed [rad/s]<"), std::string::npos);
  EXPECT_NE(svg.find(">energy 12.5<"), std::string::npos);
  EXPECT_NE(svg.find("class=\"legend\""), std::string::npos);
  // tick lines: two per tick (tick mark and grid line) on both axes
  EXPECT_GE(countElements(root, "line"), 8);
  // the segment path has two subpaths
  EXPECT_NE(svg.find("d=\"M"), std::string::npos);
}

TEST(SvgPlot, EmptyPlotIsStillAValidDocument) {
  const pt::ptree doc = parse(svgPlot({}, PlotOptions{}));
  EXPECT_EQ(doc.count("svg"), 1u);
}

TEST(SvgPlot, BadSeriesThrow) {
  PlotSeries bad{"x", {1, 2}, {1}};
  TAUEX_EXPECT_ERROR(svgPlot({bad}, PlotOptions{}), ErrorCode::kInvalidArgument, "plot.series");
  PlotSeries odd{"s", {1, 2, 3}, {1, 2, 3}};
  odd.style = PlotSeries::Style::kSegments;
  TAUEX_EXPECT_ERROR(svgPlot({odd}, PlotOptions{}), ErrorCode::kInvalidArgument, "plot.series");
  PlotOptions tiny;
  tiny.width = 10;
  TAUEX_EXPECT_ERROR(svgPlot({}, tiny), ErrorCode::kInvalidArgument, "plot");
}

}  // namespace
}  // namespace tauex::experiments
