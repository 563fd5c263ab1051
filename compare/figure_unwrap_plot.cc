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
  // Vertical axis in metres: the span position z of each section's
  // reference-axis point (windIO's span coordinate, from the root).
  const BladeSurface& surface = loft->surface();
  auto z_of = [&](double s) { return surface.Z(s).v; };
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
        map << c.u + shift << ' ' << z_of(c.s) << ' '
            << std::clamp(c.kappa, kKappaFloor, kKappaCap) << '\n';
        // Every other sample marks a forbidden zone: a stipple, not a fill.
        if (c.forbidden && j % 2 == 0 && (&c - grid[j].data()) % 2 == 0) {
          forbidden << c.u + shift << ' ' << z_of(c.s) << '\n';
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
        edges << u + k * sec.period << ' ' << z_of(sec.s) << " 0\n";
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
      text << q.x() << ' ' << z_of(q.y()) << " 0\n";
    const std::string name = "path" + std::to_string(i) + ".dat";
    data.emplace_back(name, text.str());
    plot << ", '" << name << "' using 1:2:3 with linespoints lc rgb '"
         << styles[i].colour << "' lw " << styles[i].line_width
         << (styles[i].infeasible ? " dt 2 pt 6 ps 1.2" : " dt 1 pt 7 ps 0.4")
         << " title " << GnuplotQuote(styles[i].legend);
  }
  // Side and edge names in a strip beyond the wider end section, next to
  // the ends of the edge lines they name and clear of the map and paths.
  const BladeUnwrap::Section top = unwrap.SectionAt(s1);
  const BladeUnwrap::Section bottom = unwrap.SectionAt(s0);
  const bool strip_on_top = top.period >= bottom.period;
  const BladeUnwrap::Section& end = strip_on_top ? top : bottom;
  const double z0 = z_of(s0), z1 = z_of(s1);
  const double strip = 0.05 * (z1 - z0);
  const double z_label = strip_on_top ? z1 + 0.5 * strip : z0 - 0.5 * strip;
  std::ostringstream ends;
  ends.precision(10);
  if (!located.empty()) {
    ends << located[0].front().x() << ' ' << z_of(located[0].front().y())
         << " 0 start\n"
         << located[0].back().x() << ' ' << z_of(located[0].back().y())
         << " 0 goal\n";
  }
  data.emplace_back("ends.dat", ends.str());
  // start and goal written to the right of their points, inside the map.
  plot << ", 'ends.dat' using 1:2:3:4 with labels left offset 1,0 "
          "font ',11' notitle\n";
  const double pad = 0.02 * period;
  const double x_lo = std::min(0.0, u_lo) - pad;
  const double x_hi = std::max(u_hi, period) + pad;
  std::ostringstream labels;
  auto label = [&](const std::string& text, double u) {
    if (u < x_lo || u > x_hi) return;
    labels << "set label " << GnuplotQuote(text) << " at " << u << ","
           << z_label << ",0 center front font ',11'\n";
  };
  // One TE label per trailing edge: u = 0 of the first period, then the
  // middle of each period's trailing-edge segment (next to the next u = 0).
  label("TE", k_lo * end.period);
  for (int k = k_lo; k <= k_hi; ++k) {
    const double shift = k * end.period;
    label("suction side", 0.5 * end.leading_edge + shift);
    label("LE", end.leading_edge + shift);
    label("pressure side", 0.5 * (end.leading_edge + end.side_length) + shift);
    label("TE", 0.5 * (end.side_length + end.period) + shift);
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
         << "set yrange [" << (strip_on_top ? z0 : z0 - strip) << ":"
         << (strip_on_top ? z1 + strip : z1) << "]\n"
         << "set xlabel 'u: arc length round the section from the suction "
            "side trailing edge (m)'\n"
         << "set ylabel 'span position z of the section (m, from the root)'\n"
         << "unset ztics\nset bmargin 9\nset key at screen 0.08,0.13 left top "
            "Left "
            "reverse maxrows 3 width 2\n"
         << labels.str() << plot.str();
  RunGnuplot(script.str(), data);
}

}  // namespace bladepath::compare
