#include "plot_svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "xml_escape.hpp"

namespace armkin::cli {

namespace {

/// Colours of the curves, one per joint, cycled.
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                    "#9467bd", "#8c564b", "#e377c2", "#17becf"};

/// A "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks over `span`.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step))));
  return fmt::format("{:.{}f}", std::abs(v) < step * 1e-9 ? 0.0 : v, decimals);
}

}  // namespace

std::string plot_svg(const std::string& title, const std::vector<double>& t,
                     const std::vector<PlotPanel>& panels, int width, int height) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out,
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
                 "viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" font-size=\"12\">\n"
                 "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
                 "<text x=\"{2}\" y=\"22\" text-anchor=\"middle\" font-size=\"16\">{3}</text>\n",
                 width, height, width / 2, xml_escape(title));
  const double left = 80, right = 150, top = 40, bottom = 40, gap = 50;
  const size_t n_panels = std::max<size_t>(panels.size(), 1);
  const double panel_h = (height - top - bottom - gap * static_cast<double>(n_panels - 1)) /
                         static_cast<double>(n_panels);
  const double plot_w = width - left - right;
  const double t0 = t.empty() ? 0.0 : t.front();
  const double t1 = t.empty() || t.back() <= t0 ? t0 + 1.0 : t.back();
  const auto px = [&](double time) { return left + (time - t0) / (t1 - t0) * plot_w; };
  for (size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& panel = panels[p];
    const double y_top = top + static_cast<double>(p) * (panel_h + gap);
    // The y range: the curves and the finite limits, padded.
    double lo = 0.0, hi = 0.0;
    for (const PlotSeries& series : panel.series) {
      for (double v : series.y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      if (series.lower < series.upper) {
        if (std::isfinite(series.lower)) lo = std::min(lo, series.lower);
        if (std::isfinite(series.upper)) hi = std::max(hi, series.upper);
      }
    }
    if (hi - lo < 1e-12) {
      lo -= 1.0;
      hi += 1.0;
    }
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    const auto py = [&](double v) { return y_top + (hi - v) / (hi - lo) * panel_h; };
    fmt::format_to(out,
                   "<rect x=\"{}\" y=\"{:.1f}\" width=\"{}\" height=\"{:.1f}\" fill=\"none\" "
                   "stroke=\"#444\"/>\n<text x=\"{}\" y=\"{:.1f}\" font-size=\"14\">{}</text>\n",
                   left, y_top, plot_w, panel_h, left, y_top - 6, xml_escape(panel.title));
    // Grid and tick labels.
    const double ystep = tick_step(hi - lo, 6);
    for (double v = std::ceil(lo / ystep) * ystep; v <= hi; v += ystep) {
      fmt::format_to(out,
                     "<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                     "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n",
                     left, left + plot_w, py(v), py(v), left - 6, py(v) + 4, tick_label(v, ystep));
    }
    const double tstep = tick_step(t1 - t0, 8);
    for (double v = std::ceil(t0 / tstep) * tstep; v <= t1 + 1e-12; v += tstep) {
      fmt::format_to(out,
                     "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" "
                     "stroke=\"#eee\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" "
                     "text-anchor=\"middle\">{4}</text>\n",
                     px(v), y_top, y_top + panel_h, y_top + panel_h + 14, tick_label(v, tstep));
    }
    fmt::format_to(out,
                   "<text transform=\"translate({},{:.1f}) rotate(-90)\" "
                   "text-anchor=\"middle\">{}</text>\n",
                   18, y_top + panel_h / 2, xml_escape(panel.unit));
    // Curves, limits, legend.
    for (size_t k = 0; k < panel.series.size(); ++k) {
      const PlotSeries& series = panel.series[k];
      const char* colour = kColours[k % std::size(kColours)];
      if (series.lower < series.upper) {
        for (double limit : {series.lower, series.upper}) {
          if (!std::isfinite(limit)) continue;
          fmt::format_to(out,
                         "<line x1=\"{}\" x2=\"{}\" y1=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" "
                         "stroke-dasharray=\"6 4\" stroke-width=\"1\"/>\n",
                         left, left + plot_w, py(limit), py(limit), colour);
        }
      }
      fmt::format_to(out, "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\" points=\"",
                     colour);
      for (size_t i = 0; i < series.y.size() && i < t.size(); ++i) {
        fmt::format_to(out, "{:.2f},{:.2f} ", px(t[i]), py(series.y[i]));
      }
      fmt::format_to(
          out,
          "\"/>\n<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" "
          "stroke=\"{3}\" stroke-width=\"2\"/><text x=\"{4}\" y=\"{5:.1f}\">{6}</text>\n",
          left + plot_w + 12, left + plot_w + 32, y_top + 14 + 18.0 * static_cast<double>(k),
          colour, left + plot_w + 38, y_top + 18 + 18.0 * static_cast<double>(k),
          xml_escape(series.name));
    }
  }
  fmt::format_to(out, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">t (s)</text>\n</svg>\n",
                 left + plot_w / 2, height - 8);
  return s;
}

}  // namespace armkin::cli
