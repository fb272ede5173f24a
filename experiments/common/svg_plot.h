#pragma once

// Minimal SVG figures for experiment outputs (no plotting dependency): line charts and heatmaps.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vfa::experiments {

struct LineSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = false;  ///< Logarithmic y axis (non-positive values are dropped).
  std::vector<LineSeries> series;
};

/// The SVG text of a line chart.
std::string RenderLineChart(const LineChart& chart);

/// The SVG text of side-by-side heatmaps sharing one colour scale. Each matrix is rows = y
/// (bottom to top) x cols = x over [x0, x1] x [y0, y1].
struct Heatmap {
  std::string title;
  Eigen::MatrixXd values;
};
std::string RenderHeatmaps(const std::string& title, const std::vector<Heatmap>& maps, double x0,
                           double x1, double y0, double y1, const std::string& x_label,
                           const std::string& y_label);

}  // namespace vfa::experiments
