#include "autoland/autoland_report.h"

#include <algorithm>

#include "common/output.h"
#include "common/svg_plot.h"
#include "vfa/assert.h"
#include "common/process.h"
#include "vfa/atomic_file.h"
#include "vfa/dynamics/aircraft_model.h"

namespace vfa::experiments {
namespace {

using dynamics::AircraftActionToPaperUnits;
using dynamics::AircraftStateToPaperUnits;

const char* const kStateNames[] = {"d_x_km", "d_h_km", "alpha_deg", "v_x_kmh", "v_h_kmh"};

}  // namespace

int OutcomeCode(dynamics::AutolandOutcome outcome) {
  int code = 1;
  for (const dynamics::AutolandOutcome o : dynamics::kAutolandEndings) {
    if (o == outcome) return code;
    ++code;
  }
  return 0;  // kInFlight: never the end of an episode.
}

void WriteEpisodesCsv(const std::string& path,
                      const std::vector<dynamics::AutolandEpisode>& greedy,
                      const std::vector<std::string>& baseline_names,
                      const std::vector<std::vector<dynamics::AutolandEpisode>>& baselines) {
  VFA_THROW_UNLESS(baseline_names.size() == baselines.size(),
                   "WriteEpisodesCsv(): " << baseline_names.size() << " names for "
                                          << baselines.size() << " baselines");
  std::vector<std::string> header = {"run"};
  for (const char* name : kStateNames) header.push_back(std::string("start_") + name);
  header.push_back("outcome");
  header.push_back("steps");
  for (const char* name : kStateNames) header.push_back(std::string("final_") + name);
  for (const std::string& name : baseline_names) header.push_back(name + "_outcome");
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < greedy.size(); ++k) {
    const dynamics::AutolandEpisode& e = greedy[k];
    std::vector<double> row = {static_cast<double>(k)};
    const Eigen::VectorXd start = AircraftStateToPaperUnits(e.start_state);
    const Eigen::VectorXd end = AircraftStateToPaperUnits(e.final_state);
    row.insert(row.end(), start.data(), start.data() + 5);
    row.push_back(OutcomeCode(e.outcome));
    row.push_back(e.steps);
    row.insert(row.end(), end.data(), end.data() + 5);
    for (const auto& baseline : baselines) {
      row.push_back(k < baseline.size() ? OutcomeCode(baseline[k].outcome) : 0);
    }
    rows.push_back(std::move(row));
  }
  WriteCsv(path, header, rows);
}

void WriteEpisodeFiles(const std::string& dir,
                       const std::vector<dynamics::AutolandEpisode>& episodes,
                       const std::vector<std::string>& baseline_names,
                       const std::vector<std::vector<dynamics::AutolandEpisode>>& baselines,
                       int traces) {
  WriteEpisodesCsv(dir + "/episodes.csv", episodes, baseline_names, baselines);
  for (int k = 0; k < std::min<int>(traces, static_cast<int>(episodes.size())); ++k) {
    WriteFileAtomically(dir + "/episode_" + std::to_string(k) + ".csv",
                        dynamics::AutolandEpisodeCsv(episodes[k]));
  }
}

namespace {

// V, read as the value iteration backed it up, at (d_x, d_h) points in km (row 0, 1) with
// (alpha, V_x, V_h) from `fixed` (paper units).
Eigen::VectorXd ValuesAt(const RbfNetwork& value_function, const ValueReading& reading,
                         const Eigen::MatrixXd& distances_km, const Eigen::VectorXd& fixed) {
  Eigen::MatrixXd states(5, distances_km.cols());
  for (Eigen::Index j = 0; j < distances_km.cols(); ++j) {
    Eigen::VectorXd paper(5);
    paper << distances_km(0, j), distances_km(1, j), fixed(0), fixed(1), fixed(2);
    states.col(j) = dynamics::AircraftStateFromPaperUnits(paper);
  }
  Eigen::VectorXd values;
  reading.EvaluateBatch(value_function, states, &values);
  return values;
}

}  // namespace

void WriteValueSlices(const std::string& path, const RbfNetwork& value_function,
                      const ValueReading& reading, const std::vector<Eigen::VectorXd>& fixed,
                      const std::vector<std::string>& titles) {
  constexpr int kCells = 60;
  const double x0 = 0.0, x1 = 32.0, y0 = 0.0, y1 = 9.0;  // km: the start region and below.
  std::vector<Heatmap> maps;
  for (std::size_t s = 0; s < fixed.size(); ++s) {
    Heatmap map;
    map.title = s < titles.size() ? titles[s] : "";
    map.values.resize(kCells, kCells);
    Eigen::MatrixXd points(2, kCells * kCells);
    for (int i = 0; i < kCells; ++i) {    // rows: d_h
      for (int j = 0; j < kCells; ++j) {  // cols: d_x
        points.col(i * kCells + j) << x0 + (j + 0.5) * (x1 - x0) / kCells,
            y0 + (i + 0.5) * (y1 - y0) / kCells;
      }
    }
    const Eigen::VectorXd values = ValuesAt(value_function, reading, points, fixed[s]);
    for (int i = 0; i < kCells; ++i) {
      for (int j = 0; j < kCells; ++j) map.values(i, j) = values(i * kCells + j);
    }
    maps.push_back(std::move(map));
  }
  WriteFileAtomically(path, RenderHeatmaps("Value function V over (d_x, d_h)", maps, x0, x1, y0,
                                           y1, "d_x [km]", "d_h [km]"));
}

void WriteTrajectoryPlots(const std::string& dir,
                          const std::vector<dynamics::AutolandEpisode>& episodes,
                          const LabelledPatterns* backward) {
  LineChart path{"Greedy episodes on the true simulator (and backward trajectories)", "d_x [km]",
                 "d_h [km]", false, {}};
  const dynamics::AutolandEpisode* first = nullptr;
  for (std::size_t k = 0; k < episodes.size(); ++k) {
    const dynamics::AutolandEpisode& e = episodes[k];
    if (e.states.cols() == 0) continue;
    if (first == nullptr) first = &e;
    LineSeries series{"run " + std::to_string(k) + " (" + ToString(e.outcome) + ")", {}, {}};
    for (Eigen::Index t = 0; t < e.states.cols(); ++t) {
      if (!e.states.col(t).allFinite()) break;
      const Eigen::VectorXd paper = AircraftStateToPaperUnits(e.states.col(t));
      series.x.push_back(paper(0));
      series.y.push_back(paper(1));
    }
    path.series.push_back(std::move(series));
  }
  if (backward != nullptr && backward->size() > 0) {
    // The first three backward trajectories (from the target, through P-).
    int shown = 0;
    for (int j = 0; j < backward->size() && shown < 3;) {
      const int t = backward->trajectory(j);
      LineSeries series{"backward trajectory " + std::to_string(t), {}, {}};
      for (; j < backward->size() && backward->trajectory(j) == t; ++j) {
        const Eigen::VectorXd paper = AircraftStateToPaperUnits(backward->states.col(j));
        series.x.push_back(paper(0));
        series.y.push_back(paper(1));
      }
      if (series.x.size() > 1 && t >= 0) {  // t < 0: added failure patterns, not a path.
        path.series.push_back(std::move(series));
        ++shown;
      }
    }
  }
  WriteFileAtomically(dir + "/trajectories.svg", RenderLineChart(path));
  if (first == nullptr) return;
  LineChart states{"First traced episode (" + ToString(first->outcome) + "): state over time",
                   "t [s]", "paper units / scale", false, {}};
  const double scales[] = {1.0, 1.0, 1.0, 100.0, 10.0};
  const char* labels[] = {"d_x [km]", "d_h [km]", "alpha [deg]", "V_x [100 km/h]",
                          "V_h [10 km/h]"};
  for (int i = 0; i < 5; ++i) {
    LineSeries series{labels[i], {}, {}};
    for (Eigen::Index t = 0; t < first->states.cols(); ++t) {
      if (!first->states.col(t).allFinite()) break;
      series.x.push_back(static_cast<double>(t));
      series.y.push_back(AircraftStateToPaperUnits(first->states.col(t))(i) / scales[i]);
    }
    states.series.push_back(std::move(series));
  }
  WriteFileAtomically(dir + "/landing_states.svg", RenderLineChart(states));
  LineChart actions{"First traced episode: actions over time", "t [s]", "p [100 kN], r [deg]",
                    false, {{"p [100 kN]", {}, {}}, {"r [deg per step]", {}, {}}}};
  for (Eigen::Index t = 0; t < first->actions.cols(); ++t) {
    const Eigen::VectorXd paper = AircraftActionToPaperUnits(first->actions.col(t));
    actions.series[0].x.push_back(static_cast<double>(t));
    actions.series[0].y.push_back(paper(0) / 100.0);
    actions.series[1].x.push_back(static_cast<double>(t));
    actions.series[1].y.push_back(paper(1));
  }
  WriteFileAtomically(dir + "/landing_actions.svg", RenderLineChart(actions));
}

nlohmann::json WritePngFigures(const std::string& dir, const RbfNetwork& value_function,
                               const ValueReading& reading,
                               const std::vector<Eigen::VectorXd>& fixed,
                               const std::vector<std::string>& titles, bool have_trace) {
  nlohmann::json written = nlohmann::json::array();
  std::string errors;
  // Figure 5: one pm3d map per slice, over the same grid as value_slices.svg.
  constexpr int kCells = 80;
  const double x0 = 0.0, x1 = 32.0, y0 = 0.0, y1 = 9.0;
  std::ostringstream data;
  data.precision(6);
  for (std::size_t s = 0; s < fixed.size(); ++s) {
    Eigen::MatrixXd points(2, (kCells + 1) * (kCells + 1));
    for (int j = 0; j <= kCells; ++j) {
      for (int i = 0; i <= kCells; ++i) {
        points.col(j * (kCells + 1) + i) << x0 + j * (x1 - x0) / kCells,
            y0 + i * (y1 - y0) / kCells;
      }
    }
    const Eigen::VectorXd values = ValuesAt(value_function, reading, points, fixed[s]);
    for (int j = 0; j <= kCells; ++j) {
      for (int i = 0; i <= kCells; ++i) {
        const Eigen::Index at = j * (kCells + 1) + i;
        data << points(0, at) << ' ' << points(1, at) << ' ' << values(at) << '\n';
      }
      data << '\n';
    }
    data << "\n\n";
  }
  WriteFileAtomically(dir + "/value_function.dat", data.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 640 * std::max<std::size_t>(1, fixed.size())
     << ",560 font ',10'\nset output '" << dir << "/value_function.png.tmp'\n"
     << "set multiplot layout 1," << std::max<std::size_t>(1, fixed.size())
     << " title 'Value function V over (d_x, d_h) (paper figure 5)'\n"
     << "set view map\nset xlabel 'd_x [km]'\nset ylabel 'd_h [km]'\nset cblabel 'V'\n"
     << "set xrange [" << x0 << ":" << x1 << "]\nset yrange [" << y0 << ":" << y1 << "]\n"
     << "set palette rgbformulae 33,13,10\n";
  for (std::size_t s = 0; s < fixed.size(); ++s) {
    std::string title = s < titles.size() ? titles[s] : "";
    for (char& c : title) {
      if (c == '\'') c = ' ';
    }
    gp << "set title '" << title << "' noenhanced\n"
       << "splot '" << dir << "/value_function.dat' index " << s
       << " using 1:2:3 with pm3d notitle\n";
  }
  gp << "unset multiplot\n";
  std::string message;
  if (RenderPngWithGnuplot(gp.str(), dir + "/value_function.png", &message)) {
    written.push_back("value_function.png");
  } else {
    errors = message;
  }
  // Figure 6: episode_0.csv has t, d_x_km, d_h_km, alpha_deg, v_x_kmh, v_h_kmh, p_kn, r_deg.
  if (have_trace && errors.find("not found") == std::string::npos) {
    std::ostringstream landing;
    const std::string csv = dir + "/episode_0.csv";
    landing << "set terminal pngcairo size 900,900 font ',10'\nset output '" << dir
            << "/landing.png.tmp'\nset datafile separator ','\nset key autotitle columnhead\n"
            << "set multiplot layout 4,1 title 'First evaluation episode over time (paper figure 6)'\n"
            << "set grid\nset xlabel 't [s]'\n"
            << "set ylabel 'km'\nplot '" << csv << "' using 1:2 with lines title 'd_x', '' using 1:3 with lines title 'd_h'\n"
            << "set ylabel 'km/h'\nplot '" << csv << "' using 1:5 with lines title 'V_x', '' using 1:6 with lines title 'V_h'\n"
            << "set ylabel 'deg'\nplot '" << csv << "' using 1:4 with lines title 'alpha', '' using 1:8 with steps title 'r (deg per step)'\n"
            << "set ylabel 'kN'\nplot '" << csv << "' using 1:7 with steps title 'thrust p'\n"
            << "unset multiplot\n";
    if (RenderPngWithGnuplot(landing.str(), dir + "/landing.png", &message)) {
      written.push_back("landing.png");
    } else {
      errors += (errors.empty() ? "" : "; ") + message;
    }
  }
  nlohmann::json out = {{"png", written}};
  if (!errors.empty()) {
    out["error"] = errors;
    std::fprintf(stderr, "autoland: PNG figures: %s (the SVG figures are written)\n", errors.c_str());
  }
  return out;
}

}  // namespace vfa::experiments
