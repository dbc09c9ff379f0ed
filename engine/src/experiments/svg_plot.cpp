#include "tauex/experiments/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "tauex/core/error.hpp"

namespace tauex::experiments {
namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string px(double v) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << v;
  return os.str();
}

std::string tickLabel(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0;
  std::ostringstream os;
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  os << std::fixed << std::setprecision(std::min(decimals, 6)) << v;
  return os.str();
}

// `text` with &, <, >, " escaped for XML.
std::string xmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(t);
  }
  return ticks;
}

std::string svgPlot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  TAUEX_CHECK(options.width >= 100 && options.height >= 100, ErrorCode::kInvalidArgument, "plot",
              "width and height must be at least 100 px");
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : series) {
    TAUEX_CHECK(s.x.size() == s.y.size(), ErrorCode::kInvalidArgument, "plot.series",
                "series '" + s.label + "' has x and y of different sizes");
    TAUEX_CHECK(s.style != PlotSeries::Style::kSegments || s.x.size() % 2 == 0,
                ErrorCode::kInvalidArgument, "plot.series",
                "segment series '" + s.label + "' needs an even number of points");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (options.x_min) x0 = *options.x_min;
  if (options.x_max) x1 = *options.x_max;
  if (options.y_min) y0 = *options.y_min;
  if (options.y_max) y1 = *options.y_max;
  if (!(x1 > x0)) x0 -= 0.5, x1 += 0.5;
  if (!(y1 > y0)) y0 -= 0.5, y1 += 0.5;
  if (!options.y_min && !options.y_max) {  // a little headroom
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
  }

  const double left = 70, right = 20, top = 40, bottom = 55;
  const double w = options.width - left - right;
  const double h = options.height - top - bottom;
  auto sx = [&](double x) {
    return left + (x - x0) / (x1 - x0) * w;
  };
  auto sy = [&](double y) {
    return top + h - (y - y0) / (y1 - y0) * h;
  };

  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << options.width
     << "\" height=\"" << options.height << "\" viewBox=\"0 0 " << options.width << ' '
     << options.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  os << "<rect x=\"0\" y=\"0\" width=\"" << options.width << "\" height=\"" << options.height
     << "\" fill=\"white\"/>\n";
  os << "<text class=\"title\" x=\"" << px(left + w / 2) << "\" y=\"22\" text-anchor=\"middle\" "
     << "font-size=\"14\">" << xmlEscape(options.title) << "</text>\n";

  // axes, grid and ticks
  os << "<g class=\"axes\" stroke=\"black\" fill=\"none\">\n";
  os << "<rect x=\"" << px(left) << "\" y=\"" << px(top) << "\" width=\"" << px(w) << "\" height=\""
     << px(h) << "\"/>\n</g>\n";
  const std::vector<double> xt = niceTicks(x0, x1);
  const std::vector<double> yt = niceTicks(y0, y1);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  os << "<g class=\"ticks\">\n";
  for (double t : xt) {
    os << "<line x1=\"" << px(sx(t)) << "\" y1=\"" << px(top + h) << "\" x2=\"" << px(sx(t))
       << "\" y2=\"" << px(top + h + 5) << "\" stroke=\"black\"/>"
       << "<line x1=\"" << px(sx(t)) << "\" y1=\"" << px(top) << "\" x2=\"" << px(sx(t))
       << "\" y2=\"" << px(top + h) << "\" stroke=\"#e0e0e0\"/>"
       << "<text x=\"" << px(sx(t)) << "\" y=\"" << px(top + h + 18) << "\" text-anchor=\"middle\">"
       << tickLabel(t, xstep) << "</text>\n";
  }
  for (double t : yt) {
    os << "<line x1=\"" << px(left - 5) << "\" y1=\"" << px(sy(t)) << "\" x2=\"" << px(left)
       << "\" y2=\"" << px(sy(t)) << "\" stroke=\"black\"/>"
       << "<line x1=\"" << px(left) << "\" y1=\"" << px(sy(t)) << "\" x2=\"" << px(left + w)
       << "\" y2=\"" << px(sy(t)) << "\" stroke=\"#e0e0e0\"/>"
       << "<text x=\"" << px(left - 8) << "\" y=\"" << px(sy(t) + 4) << "\" text-anchor=\"end\">"
       << tickLabel(t, ystep) << "</text>\n";
  }
  os << "</g>\n";
  os << "<text class=\"xlabel\" x=\"" << px(left + w / 2) << "\" y=\"" << options.height - 12
     << "\" text-anchor=\"middle\">" << xmlEscape(options.x_label) << "</text>\n";
  os << "<text class=\"ylabel\" x=\"16\" y=\"" << px(top + h / 2)
     << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << px(top + h / 2) << ")\">"
     << xmlEscape(options.y_label) << "</text>\n";

  // data, clipped to the plot area
  os << "<clipPath id=\"plot-area\"><rect x=\"" << px(left) << "\" y=\"" << px(top) << "\" width=\""
     << px(w) << "\" height=\"" << px(h) << "\"/></clipPath>\n";
  std::size_t palette = 0;
  std::vector<std::pair<std::string, std::string>> legend;
  for (const PlotSeries& s : series) {
    const std::string color = s.color.empty() ? kPalette[palette++ % 8] : s.color;
    const auto finite = [&s](std::size_t i) {
      return std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
    };
    os << "<g class=\"series\" clip-path=\"url(#plot-area)\">\n";
    if (s.style != PlotSeries::Style::kScatter) {
      os << "<path fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << s.width
         << "\" d=\"";
      if (s.style == PlotSeries::Style::kSegments) {
        for (std::size_t i = 0; i + 1 < s.x.size(); i += 2) {
          if (!finite(i) || !finite(i + 1)) continue;
          os << 'M' << px(sx(s.x[i])) << ' ' << px(sy(s.y[i])) << 'L' << px(sx(s.x[i + 1])) << ' '
             << px(sy(s.y[i + 1]));
        }
      } else {
        bool pen_down = false;
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (finite(i)) os << (pen_down ? 'L' : 'M') << px(sx(s.x[i])) << ' ' << px(sy(s.y[i]));
          pen_down = finite(i);
        }
      }
      os << "\"/>\n";
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (s.style == PlotSeries::Style::kSegments || !finite(i)) continue;  // markers
      os << "<circle cx=\"" << px(sx(s.x[i])) << "\" cy=\"" << px(sy(s.y[i])) << "\" r=\""
         << s.marker_radius << "\" fill=\"" << color << "\"/>\n";
    }
    os << "</g>\n";
    if (!s.label.empty()) legend.emplace_back(s.label, color);
  }

  if (!options.notes.empty()) {
    os << "<g class=\"notes\">\n";
    for (std::size_t i = 0; i < options.notes.size(); ++i) {
      os << "<text x=\"" << px(left + 8) << "\" y=\"" << px(top + 16 + 15 * i) << "\">"
         << xmlEscape(options.notes[i]) << "</text>\n";
    }
    os << "</g>\n";
  }
  if (!legend.empty()) {
    const double lx = left + w - 170;
    const double ly = top + 10;
    os << "<g class=\"legend\">\n<rect x=\"" << px(lx) << "\" y=\"" << px(ly)
       << "\" width=\"160\" height=\"" << 18 * legend.size() + 8
       << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\"/>\n";
    for (std::size_t i = 0; i < legend.size(); ++i) {
      const double y = ly + 16 + 18 * static_cast<double>(i);
      os << "<line x1=\"" << px(lx + 8) << "\" y1=\"" << px(y - 4) << "\" x2=\"" << px(lx + 30)
         << "\" y2=\"" << px(y - 4) << "\" stroke=\"" << legend[i].second
         << "\" stroke-width=\"3\"/><text x=\"" << px(lx + 36) << "\" y=\"" << px(y) << "\">"
         << xmlEscape(legend[i].first) << "</text>\n";
    }
    os << "</g>\n";
  }
  os << "</svg>\n";
  return os.str();
}

}  // namespace tauex::experiments
