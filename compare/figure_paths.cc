// The 3-D and section views of a problem's paths, cropped to the span band
// the paths cover.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "compare/figure_style.h"
#include "compare/figure_unwrap.h"
#include "compare/figures.h"

namespace bladepath::compare {
namespace {

// A blade's outline between spans s0 and s1: section rings and lines along
// the span, from the loft's own parameterisation.
std::string BladeWireframe(const BladeLoftFace& loft, double s0, double s1) {
  std::ostringstream out;
  out.precision(9);
  constexpr int kRings = 7, kRing = 180, kLines = 24, kAlong = 40;
  for (int r = 0; r < kRings; ++r) {
    const double s = s0 + (s1 - s0) * r / (kRings - 1);
    for (int k = 0; k <= kRing; ++k) {
      // k = kRing closes the section across the trailing-edge segment.
      const Vec3 p = loft.SurfacePoint(2.0 * M_PI * (k % kRing) / kRing, s);
      out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "\n\n";
  }
  for (int k = 0; k < kLines; ++k) {
    for (int j = 0; j <= kAlong; ++j) {
      const Vec3 p = loft.SurfacePoint(2.0 * M_PI * k / kLines,
                                       s0 + (s1 - s0) * j / kAlong);
      out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "\n\n";
  }
  return out.str();
}

// The extent of every point of gnuplot data (x y z per line).
void Extend(const std::string& data, Vec3* lo, Vec3* hi) {
  std::istringstream in(data);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    Vec3 p;
    if (ls >> p.x() >> p.y() >> p.z()) {
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    }
  }
}

// A tick step of 1, 2 or 5 times a power of ten giving about `ticks` ticks.
double TickStep(double range, int ticks) {
  const double raw = std::max(range, 1e-9) / ticks;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  // The nice step nearest the raw one (in ratio).
  double best = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (std::abs(std::log(m * decade / raw)) < std::abs(std::log(best / raw)))
      best = m * decade;
  }
  return best;
}

}  // namespace

void PlotPaths(const Problem& problem,
               const std::vector<LabelledPath>& given_paths,
               const std::string& png) {
  const std::vector<LabelledPath> paths = InDrawingOrder(given_paths);
  const Solid& solid = *problem.solid;
  const std::vector<PathStyle> styles = StylePaths(solid, paths);
  // The band the paths cover, with a margin of a quarter of it each way.
  Vec3 lo = problem.start.cwiseMin(problem.goal);
  Vec3 hi = problem.start.cwiseMax(problem.goal);
  for (const LabelledPath& p : paths) {
    for (Eigen::Index i = 0; i < p.path.rows(); ++i) {
      lo = lo.cwiseMin(p.path.row(i).transpose());
      hi = hi.cwiseMax(p.path.row(i).transpose());
    }
  }
  double s0 = 0.0, s1 = 1.0;
  const BladeLoftFace* loft = BladeLoftOf(solid, &s0, &s1);
  std::string wire;
  const BoundingBox& box = solid.bounding_box();
  if (loft != nullptr) {
    const BladeSurface& S = loft->surface();
    double a = 1.0, b = 0.0;
    auto span = [&](const Vec3& p) {
      const double s = S.SectionSpan(p);
      a = std::min(a, s);
      b = std::max(b, s);
    };
    span(problem.start);
    span(problem.goal);
    for (const LabelledPath& p : paths) {
      for (Eigen::Index i = 0; i < p.path.rows(); ++i)
        span(p.path.row(i).transpose());
    }
    const double m = std::max(0.25 * (b - a), 0.005);
    wire = BladeWireframe(*loft, std::max(s0, a - m), std::min(s1, b + m));
  } else {
    const double m =
        std::max(0.25 * (hi.z() - lo.z()), 0.05 * (box.max.z() - box.min.z()));
    wire = SolidWireframe(solid, lo.z() - m, hi.z() + m, 9, 72);
  }
  Extend(wire, &lo, &hi);
  const Vec3 pad = 0.03 * (hi - lo).cwiseMax(Vec3::Constant(1e-6));
  lo -= pad;
  hi += pad;
  std::vector<std::pair<std::string, std::string>> data = {{"solid.dat", wire}};
  // One list of curves, drawn in 3-D (x:y:z) and in the section view (x:y).
  std::vector<std::string> files = {"solid.dat"},
                           styles_of = {
                               "with lines lc rgb '#b0b0b0' lw 0.6 notitle"};
  for (size_t i = 0; i < paths.size(); ++i) {
    std::ostringstream text;
    text.precision(12);
    for (Eigen::Index k = 0; k < paths[i].path.rows(); ++k) {
      text << paths[i].path(k, 0) << ' ' << paths[i].path(k, 1) << ' '
           << paths[i].path(k, 2) << '\n';
    }
    const std::string name = "path" + std::to_string(i) + ".dat";
    data.emplace_back(name, text.str());
    // Points only where they can be told apart.
    const bool points = paths[i].path.rows() <= 200;
    std::ostringstream style;
    style << "with " << (points ? "linespoints" : "lines") << " lc rgb '"
          << styles[i].colour << "' lw " << styles[i].line_width
          << (styles[i].infeasible ? " dt 2 pt 6 ps 1.0" : " dt 1 pt 7 ps 0.5")
          << " title " << GnuplotQuote(styles[i].legend);
    files.push_back(name);
    styles_of.push_back(style.str());
  }
  std::ostringstream ends;
  ends.precision(12);
  ends << problem.start.x() << ' ' << problem.start.y() << ' '
       << problem.start.z() << " start\n"
       << problem.goal.x() << ' ' << problem.goal.y() << ' ' << problem.goal.z()
       << " goal\n";
  data.emplace_back("ends.dat", ends.str());
  std::ostringstream plot, section;
  plot << "splot ";
  section << "plot ";
  for (size_t i = 0; i < files.size(); ++i) {
    plot << (i ? ", '" : "'") << files[i] << "' using 1:2:3 " << styles_of[i];
    section << (i ? ", '" : "'") << files[i] << "' using 1:2 " << styles_of[i];
  }
  plot << ", 'ends.dat' using 1:2:3:4 with labels offset 1,1 font ',12' "
          "notitle\n";
  section << ", 'ends.dat' using 1:2:4 with labels offset 1,1 font ',12' "
             "notitle\n";
  // True shape where the band is not much taller than it is wide; else the
  // span axis is compressed to keep the section readable.
  const Vec3 size = hi - lo;
  const bool equal = size.z() <= 2.0 * size.head<2>().maxCoeff();
  // The section view keeps true shape unless a thin section would be a
  // sliver: then the panel is not to scale, and the title says so.
  const double aspect = size.y() / std::max(size.x(), 1e-9);
  const bool stretched = aspect < 0.4 || aspect > 2.5;
  // The key sits under all three panels (at screen), in columns of up to
  // four entries, so the panels keep one size.
  const double key_top = 0.05 + 0.035 * std::min<size_t>(paths.size(), 4);
  // Ticks in proportion to an axis' drawn length, so a thin axis is not
  // crowded with labels.
  // Compressed, z is drawn no longer than x and y.
  const double widest = equal ? size.maxCoeff() : size.head<2>().maxCoeff();
  auto ticks = [&](double extent) {
    return std::max(1, static_cast<int>(std::lround(5.0 * extent / widest)));
  };
  std::ostringstream script;
  script << "set terminal pngcairo noenhanced size 1500,720 font ',10'\n"
         << "set output "
         << GnuplotQuote(std::filesystem::absolute(png).string()) << "\n"
         << "set multiplot title "
         << GnuplotQuote("Paths on " + problem.name +
                         (equal ? "" : " (span axis compressed)"))
         << "\n"
         << "set xrange [" << lo.x() << ":" << hi.x() << "]\n"
         << "set yrange [" << lo.y() << ":" << hi.y() << "]\n"
         << "set zrange [" << lo.z() << ":" << hi.z() << "]\n"
         << "set xtics " << TickStep(size.x(), ticks(size.x()))
         << "\nset ytics " << TickStep(size.y(), ticks(size.y()))
         << "\nset ztics " << TickStep(size.z(), equal ? ticks(size.z()) : 5)
         << "\nset ticslevel 0\n"
         << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset zlabel 'z (m)'\n"
         << "set key at screen 0.02," << key_top
         << " left top Left reverse maxrows 4 width 2\n";
  const char* views[] = {"60,30", "60,120"};
  for (int v = 0; v < 2; ++v) {
    script << "set size 0.33," << 0.93 - key_top << "\nset origin " << 0.33 * v
           << "," << key_top << "\n"
           << "set title 'view " << v + 1 << "'\nset view " << views[v]
           << ",0.85\n"
           << (equal ? "set view equal xyz\n" : "set view equal xy\n")
           << plot.str() << "unset key\n";
  }
  script << "set size 0.33," << 0.93 - key_top << "\nset origin 0.66,"
         << key_top << "\nset title "
         << GnuplotQuote(stretched ? "section view (along z, not to scale)"
                                   : "section view (along z)")
         << "\n"
         << (stretched ? "set size ratio 0.8\n" : "set size ratio -1\n")
         << "set xlabel 'x (m)'\nset ylabel 'y (m)'\n"
         << "set xtics autofreq\nset ytics autofreq\n"
         << section.str() << "unset multiplot\n";
  RunGnuplot(script.str(), data);
}

}  // namespace bladepath::compare
