#pragma once
// SVG plots of a trajectory over time: stacked panels of curves sharing the time axis, with
// dashed limit lines, for reports (armkin plot).
#include <string>
#include <vector>

namespace armkin::cli {

/// One curve of a panel and its limits (drawn dashed at +-limit when finite).
struct PlotSeries {
  std::string name;
  std::vector<double> y;
  double lower = 0.0, upper = 0.0;  ///< equal: no limit lines
};

/// A panel: its title, the unit of its y axis and its curves (same length as the time axis).
struct PlotPanel {
  std::string title;
  std::string unit;
  std::vector<PlotSeries> series;
};

/// The SVG document of the panels stacked over the shared time axis t (s), width x height px.
std::string plot_svg(const std::string& title, const std::vector<double>& t,
                     const std::vector<PlotPanel>& panels, int width = 900, int height = 960);

}  // namespace armkin::cli
