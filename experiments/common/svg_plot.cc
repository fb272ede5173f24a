#include "common/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace vfa::experiments {
namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", v);
  return buffer;
}

// Viridis-like ramp from dark blue through green to yellow.
std::string Color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(-0.1 + 1.2 * t * t, 0.0, 1.0);
  const double g = std::clamp(0.05 + 0.85 * t, 0.0, 1.0);
  const double b = std::clamp(0.35 + 0.5 * std::sin(3.14159 * (0.5 + t)) * 0.6 + 0.2 * (1 - t), 0.0, 1.0);
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "#%02x%02x%02x", static_cast<int>(255 * r),
                static_cast<int>(255 * g), static_cast<int>(255 * b));
  return buffer;
}

}  // namespace

std::string RenderLineChart(const LineChart& chart) {
  const double width = 640, height = 420, left = 70, right = 20, top = 40, bottom = 50;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  auto ty = [&](double y) { return chart.log_y ? std::log10(y) : y; };
  for (const auto& s : chart.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (chart.log_y && !(s.y[i] > 0)) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, ty(s.y[i]));
      ymax = std::max(ymax, ty(s.y[i]));
    }
  }
  if (!(xmax > xmin)) xmax = xmin + 1;
  if (!(ymax > ymin)) ymax = ymin + 1;
  auto px = [&](double x) { return left + (x - xmin) / (xmax - xmin) * (width - left - right); };
  auto py = [&](double y) { return height - bottom - (y - ymin) / (ymax - ymin) * (height - top - bottom); };
  std::ostringstream out;
  out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  out << "<text x='" << width / 2 << "' y='22' text-anchor='middle' font-size='15'>"
      << Escape(chart.title) << "</text>\n";
  out << "<rect x='" << left << "' y='" << top << "' width='" << width - left - right
      << "' height='" << height - top - bottom << "' fill='none' stroke='black'/>\n";
  for (int t = 0; t <= 4; ++t) {
    const double xv = xmin + (xmax - xmin) * t / 4, yv = ymin + (ymax - ymin) * t / 4;
    out << "<text x='" << px(xv) << "' y='" << height - bottom + 16 << "' text-anchor='middle'>"
        << Number(xv) << "</text>\n";
    out << "<text x='" << left - 6 << "' y='" << py(yv) + 4 << "' text-anchor='end'>"
        << Number(chart.log_y ? std::pow(10, yv) : yv) << "</text>\n";
    out << "<line x1='" << left << "' x2='" << width - right << "' y1='" << py(yv) << "' y2='"
        << py(yv) << "' stroke='#ddd'/>\n";
  }
  out << "<text x='" << width / 2 << "' y='" << height - 12 << "' text-anchor='middle'>"
      << Escape(chart.x_label) << "</text>\n";
  out << "<text x='16' y='" << height / 2 << "' text-anchor='middle' transform='rotate(-90 16 "
      << height / 2 << ")'>" << Escape(chart.y_label) << "</text>\n";
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const auto& s = chart.series[k];
    out << "<polyline fill='none' stroke='" << kColors[k % 6] << "' stroke-width='1.5' points='";
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (chart.log_y && !(s.y[i] > 0)) continue;
      out << px(s.x[i]) << ',' << py(ty(s.y[i])) << ' ';
    }
    out << "'/>\n<text x='" << width - right - 8 << "' y='" << top + 18 + 16 * k
        << "' text-anchor='end' fill='" << kColors[k % 6] << "'>" << Escape(s.label) << "</text>\n";
  }
  out << "</svg>\n";
  return out.str();
}

std::string RenderHeatmaps(const std::string& title, const std::vector<Heatmap>& maps, double x0,
                           double x1, double y0, double y1, const std::string& x_label,
                           const std::string& y_label) {
  const double panel = 300, gap = 40, left = 60, top = 50, bottom = 60;
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (const auto& m : maps) {
    vmin = std::min(vmin, m.values.minCoeff());
    vmax = std::max(vmax, m.values.maxCoeff());
  }
  if (!(vmax > vmin)) vmax = vmin + 1;
  const double width = left + maps.size() * (panel + gap) + 60;
  const double height = top + panel + bottom;
  std::ostringstream out;
  out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  out << "<text x='" << width / 2 << "' y='22' text-anchor='middle' font-size='15'>"
      << Escape(title) << "</text>\n";
  for (std::size_t p = 0; p < maps.size(); ++p) {
    const Eigen::MatrixXd& v = maps[p].values;
    const double ox = left + p * (panel + gap);
    const double cw = panel / v.cols(), ch = panel / v.rows();
    out << "<text x='" << ox + panel / 2 << "' y='" << top - 8 << "' text-anchor='middle'>"
        << Escape(maps[p].title) << "</text>\n";
    for (Eigen::Index r = 0; r < v.rows(); ++r) {
      for (Eigen::Index c = 0; c < v.cols(); ++c) {
        out << "<rect x='" << ox + c * cw << "' y='" << top + panel - (r + 1) * ch << "' width='"
            << cw + 0.5 << "' height='" << ch + 0.5 << "' fill='"
            << Color((v(r, c) - vmin) / (vmax - vmin)) << "'/>";
      }
      out << '\n';
    }
    out << "<text x='" << ox << "' y='" << top + panel + 16 << "'>" << Number(x0) << "</text>";
    out << "<text x='" << ox + panel << "' y='" << top + panel + 16 << "' text-anchor='end'>"
        << Number(x1) << "</text>";
    out << "<text x='" << ox + panel / 2 << "' y='" << top + panel + 34 << "' text-anchor='middle'>"
        << Escape(x_label) << "</text>\n";
  }
  out << "<text x='" << left - 6 << "' y='" << top + panel << "' text-anchor='end'>" << Number(y0)
      << "</text><text x='" << left - 6 << "' y='" << top + 10 << "' text-anchor='end'>"
      << Number(y1) << "</text>";
  out << "<text x='20' y='" << top + panel / 2 << "' text-anchor='middle' transform='rotate(-90 20 "
      << top + panel / 2 << ")'>" << Escape(y_label) << "</text>\n";
  out << "<text x='" << width - 50 << "' y='" << height - 20 << "'>colour: " << Number(vmin)
      << " .. " << Number(vmax) << "</text>\n</svg>\n";
  return out.str();
}

}  // namespace vfa::experiments
