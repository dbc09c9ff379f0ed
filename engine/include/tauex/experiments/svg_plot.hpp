#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tauex::experiments {

/// One data series of a plot, in data units.
struct PlotSeries {
  enum class Style {
    kLine,      ///< polyline through (x[i], y[i]) with a marker at each point
    kScatter,   ///< markers only
    kSegments,  ///< independent segments (x[2i], y[2i]) → (x[2i+1], y[2i+1]), thin, no markers
  };
  std::string label;  ///< legend text (no legend entry when empty)
  std::vector<double> x, y;
  Style style = Style::kLine;
  std::string color;           ///< SVG colour; empty → the next colour of the default palette
  double width = 2.0;          ///< stroke width [px]
  double marker_radius = 3.0;  ///< radius of the markers [px]

  PlotSeries() = default;
  /// A line with the given label and points (defaults for the rest).
  explicit PlotSeries(std::string label, std::vector<double> x = {}, std::vector<double> y = {})
      : label(std::move(label)), x(std::move(x)), y(std::move(y)) {}

  /// Appends the point (x, y).
  void add(double px, double py) {
    x.push_back(px);
    y.push_back(py);
  }
};

/// Layout and labels of a plot.
struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 640;                                   ///< [px]
  int height = 420;                                  ///< [px]
  std::optional<double> x_min, x_max, y_min, y_max;  ///< fixed axis ranges (default: the data)
  std::vector<std::string> notes;  ///< text lines printed at the top left inside the plot area
};

/// Tick positions covering [lo, hi] with a 1-2-5 step giving about `target` ticks.
std::vector<double> niceTicks(double lo, double hi, int target = 6);

/// A standalone SVG 1.1 document (plain text, no scripts) of the series on linear axes with
/// ticks, tick labels, axis labels, a title and a legend. Non-finite points are skipped (a line
/// is broken there).
/// \throws tauex::Error (invalid_argument) if a series has x and y of different sizes, or the
///         size is odd for kSegments, or width/height are below 100 px.
std::string svgPlot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace tauex::experiments
