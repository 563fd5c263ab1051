// The unwrapped blade figure (docs/figures.md): span against chordwise arc
// length, curvature as a colour map, the paths and the foot's forbidden
// zones on it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "compare/figure_style.h"
#include "compare/figure_unwrap.h"
#include "compare/figures.h"

namespace bladepath::compare {
namespace {

constexpr int kSpans = 121;
constexpr int kPoints = 360;
// One colour scale for every blade figure: curvature below the floor (1/m)
// is drawn as the palette's lowest colour, above the cap (trailing-edge
// corners, where it is undefined) as its highest.
constexpr double kKappaFloor = 0.05;
constexpr double kKappaCap = 200.0;

}  // namespace

void PlotUnwrapped(const Problem& problem,
                   const std::vector<PathInput>& given_paths,
                   const std::string& png) {
  const std::vector<PathInput> paths = InDrawingOrder(given_paths);
  double s0 = 0.0, s1 = 1.0;
  const BladeLoftFace* loft = BladeLoftOf(*problem.solid, &s0, &s1);
  if (loft == nullptr) {
    throw std::runtime_error("PlotUnwrapped: " + problem.name +
                             " is not a windio_blade problem");
  }
  const BladeUnwrap unwrap(*loft);
  const std::vector<PathStyle> styles = StylePaths(*problem.solid, paths);
  std::vector<std::vector<Eigen::Vector2d>> located;
  double u_lo = 0.0, u_hi = 0.0;
  for (const PathInput& p : paths) {
    located.push_back(unwrap.LocatePath(p.path));
    for (const Eigen::Vector2d& q : located.back()) {
      u_lo = std::min(u_lo, q.x());
      u_hi = std::max(u_hi, q.x());
    }
  }
  const auto grid =
      CurvatureGrid(unwrap, s0, s1, kSpans, kPoints, problem.robot);
  std::vector<BladeUnwrap::Section> sections;
  double period = 0.0;
  for (const auto& row : grid) {
    sections.push_back(unwrap.SectionAt(row.front().s));
    period = std::max(period, sections.back().period);
  }
  u_hi = std::max(u_hi, period);
  // Whole periods the paths reach beyond [0, period]: the map repeats there.
  const int k_lo = static_cast<int>(std::floor(u_lo / period));
  const int k_hi = static_cast<int>(std::ceil(u_hi / period)) - 1;
  std::vector<std::pair<std::string, std::string>> data;
  std::ostringstream plot, edges, forbidden;
  plot << "splot ";
  int forbidden_count = 0;
  for (int k = k_lo; k <= k_hi; ++k) {
    std::ostringstream map;
    for (size_t j = 0; j < grid.size(); ++j) {
      const double shift = k * sections[j].period;
      for (const CurvatureSample& c : grid[j]) {
        map << c.u + shift << ' ' << c.s << ' '
            << std::clamp(c.kappa, kKappaFloor, kKappaCap) << '\n';
        // Every other sample marks a forbidden zone: a stipple, not a fill.
        if (c.forbidden && j % 2 == 0 && (&c - grid[j].data()) % 2 == 0) {
          forbidden << c.u + shift << ' ' << c.s << '\n';
          ++forbidden_count;
        }
      }
      map << '\n';
    }
    const std::string name = "map" + std::to_string(k - k_lo) + ".dat";
    data.emplace_back(name, map.str());
    plot << (k == k_lo ? "" : ", ") << "'" << name
         << "' using 1:2:3 with pm3d notitle";
    // Edges: suction trailing edge, leading edge, pressure trailing edge.
    const double BladeUnwrap::Section::*fields[] = {
        &BladeUnwrap::Section::leading_edge,
        &BladeUnwrap::Section::side_length};
    for (int e = -1; e < 2; ++e) {
      for (const BladeUnwrap::Section& sec : sections) {
        const double u = e < 0 ? 0.0 : sec.*fields[e];
        edges << u + k * sec.period << ' ' << sec.s << " 0\n";
      }
      edges << "\n\n";
    }
  }
  data.emplace_back("edges.dat", edges.str());
  plot << ", 'edges.dat' using 1:2:3 with lines lc rgb '#000000' lw 1 dt 3 "
          "title 'trailing edges (u = 0, end of the pressure side) and "
          "leading edge'";
  if (forbidden_count > 0) {
    data.emplace_back("forbidden.dat", forbidden.str());
    std::ostringstream t;
    t << "forbidden foot zone: kappa r^2/2 > " << problem.robot->foot_tolerance
      << " m (r = " << problem.robot->foot_radius << " m)";
    plot << ", 'forbidden.dat' using 1:2:(0) with points pt 1 ps 0.5 lc rgb "
            "'#7b3294' title "
         << GnuplotQuote(t.str());
  }
  for (size_t i = 0; i < paths.size(); ++i) {
    std::ostringstream text;
    text.precision(10);
    for (const Eigen::Vector2d& q : located[i])
      text << q.x() << ' ' << q.y() << " 0\n";
    const std::string name = "path" + std::to_string(i) + ".dat";
    data.emplace_back(name, text.str());
    plot << ", '" << name << "' using 1:2:3 with linespoints lc rgb '"
         << styles[i].colour << "' lw " << styles[i].line_width
         << (styles[i].infeasible ? " dt 2 pt 6 ps 1.2" : " dt 1 pt 7 ps 0.4")
         << " title " << GnuplotQuote(styles[i].legend);
  }
  std::ostringstream ends;
  ends.precision(10);
  if (!located.empty()) {
    ends << located[0].front().x() << ' ' << located[0].front().y()
         << " 0 start\n"
         << located[0].back().x() << ' ' << located[0].back().y()
         << " 0 goal\n";
  }
  data.emplace_back("ends.dat", ends.str());
  plot << ", 'ends.dat' using 1:2:3:4 with labels offset 0,1 font ',11' "
          "notitle\n";
  // Side and edge names along the section they are written at.
  // Near the top or the bottom of the view, whichever section is wider.
  const BladeUnwrap::Section top = unwrap.SectionAt(s0 + 0.97 * (s1 - s0));
  const BladeUnwrap::Section bottom = unwrap.SectionAt(s0 + 0.03 * (s1 - s0));
  const BladeUnwrap::Section mid = top.period >= bottom.period ? top : bottom;
  const double s_label = mid.s;
  const double pad = 0.02 * period;
  const double x_lo = std::min(0.0, u_lo) - pad;
  const double x_hi = std::max(u_hi, period) + pad;
  std::ostringstream labels;
  auto label = [&](const std::string& text, double u) {
    if (u < x_lo || u > x_hi) return;
    labels << "set label " << GnuplotQuote(text) << " at " << u << ","
           << s_label << ",0 center front font ',11'\n";
  };
  // One TE label per trailing edge: u = 0 of the first period, then the
  // middle of each period's trailing-edge segment (next to the next u = 0).
  label("TE", k_lo * mid.period);
  for (int k = k_lo; k <= k_hi; ++k) {
    const double shift = k * mid.period;
    label("suction side", 0.5 * mid.leading_edge + shift);
    label("LE", mid.leading_edge + shift);
    label("pressure side", 0.5 * (mid.leading_edge + mid.side_length) + shift);
    label("TE", 0.5 * (mid.side_length + mid.period) + shift);
  }
  std::ostringstream script;
  script << "set terminal pngcairo noenhanced size 1400,860 font ',10'\n"
         << "set output "
         << GnuplotQuote(std::filesystem::absolute(png).string()) << "\n"
         << "set title " << GnuplotQuote("Unwrapped blade: " + problem.name)
         << "\n"
         << "set view map\nset pm3d map corners2color c1\nset pm3d at b\n"
         << "set palette defined (0 '#ffffff', 1 '#e0e0e0', 2 '#a0a0a0', 3 "
            "'#404040')\n"
         << "set logscale cb\nset cbrange [" << kKappaFloor << ":" << kKappaCap
         << "]\nset cblabel "
         << GnuplotQuote("largest |principal curvature| (1/m; top colour " +
                         std::to_string(int(kKappaCap)) + " and above)")
         << "\n"
         << "set xrange [" << x_lo << ":" << x_hi << "]\n"
         << "set yrange [" << s0 << ":" << s1 << "]\n"
         << "set xlabel 'u: arc length round the section from the suction "
            "side trailing edge (m)'\n"
         << "set ylabel 'span s (windIO, 0 root to 1 tip)'\n"
         << "unset ztics\nset bmargin 9\nset key at screen 0.08,0.13 left top "
            "Left "
            "reverse maxrows 3 width 2\n"
         << labels.str() << plot.str();
  RunGnuplot(script.str(), data);
}

}  // namespace bladepath::compare
