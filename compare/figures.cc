#include "compare/figures.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace bladepath::compare {
namespace fs = std::filesystem;

namespace {

// Distance along the ray from `centre` in direction `dir` to the boundary.
double RayToBoundary(const Solid& solid, const Vec3& centre, const Vec3& dir,
                     double reach) {
  if (!solid.Inside(centre)) return 0.0;
  double lo = 0.0, hi = reach;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (solid.Inside(centre + mid * dir) ? lo : hi) = mid;
  }
  return lo;
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string SolidWireframe(const Solid& solid, int rings, int rays) {
  const BoundingBox& box = solid.bounding_box();
  return SolidWireframe(solid, box.min.z(), box.max.z(), rings, rays);
}

std::string SolidWireframe(const Solid& solid, double z0, double z1, int rings,
                           int rays) {
  BoundingBox box = solid.bounding_box();
  box.min.z() = std::max(box.min.z(), z0);
  box.max.z() = std::min(box.max.z(), z1);
  const Vec3 size = box.max - box.min;
  const double reach = size.head<2>().norm();
  std::ostringstream out;
  out.precision(9);
  auto point = [&](double z, int k) {
    const double t = 2 * M_PI * k / rays;
    Vec3 centre(0.5 * (box.min.x() + box.max.x()),
                0.5 * (box.min.y() + box.max.y()), z);
    const Vec3 dir(std::cos(t), std::sin(t), 0.0);
    return Vec3(centre + RayToBoundary(solid, centre, dir, reach) * dir);
  };
  // Slightly inside the end caps so the rays start inside the solid.
  auto z_at = [&](int r) {
    return box.min.z() + size.z() * (1e-6 + (1 - 2e-6) * r / (rings - 1));
  };
  for (int r = 0; r < rings; ++r) {
    for (int k = 0; k <= rays; ++k) {
      const Vec3 p = point(z_at(r), k % rays);
      out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "\n\n";
  }
  for (int k = 0; k < rays; k += 6) {
    for (int r = 0; r < rings; ++r) {
      const Vec3 p = point(z_at(r), k);
      out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "\n\n";
  }
  return out.str();
}

void RunGnuplot(
    const std::string& script,
    const std::vector<std::pair<std::string, std::string>>& data_files) {
  char tmpl[] = "/tmp/bladepath-plot-XXXXXX";
  if (mkdtemp(tmpl) == nullptr)
    throw std::runtime_error("cannot create a temp dir");
  const fs::path dir(tmpl);
  for (const auto& [name, text] : data_files) std::ofstream(dir / name) << text;
  std::ofstream(dir / "plot.gp") << script;
  const std::string cmd =
      "cd '" + dir.string() + "' && gnuplot plot.gp 2>gnuplot.err";
  const int rc = std::system(cmd.c_str());
  std::ifstream err(dir / "gnuplot.err");
  std::string first;
  std::getline(err, first);
  fs::remove_all(dir);
  if (rc != 0) throw std::runtime_error("gnuplot failed: " + first);
}

void PlotProfile(const std::string& profile_csv, const std::string& png) {
  std::ifstream in(profile_csv);
  if (!in) throw std::runtime_error("cannot read " + profile_csv);
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::ostringstream> per_solver;
  std::map<std::string, std::string> last_rho;
  double tau_max = 2.0;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string tau, solver, rho;
    std::getline(ls, tau, ',');
    std::getline(ls, solver, ',');
    std::getline(ls, rho, ',');
    per_solver[solver] << tau << ' ' << rho << '\n';
    last_rho[solver] = rho;
    tau_max = std::max(tau_max, std::stod(tau));
  }
  // Each curve runs on to the right edge: its fraction holds from its last
  // step on (a single step would draw nothing).
  for (auto& [solver, text] : per_solver) {
    text << tau_max << ' ' << last_rho[solver] << '\n';
  }
  std::vector<std::pair<std::string, std::string>> data;
  std::ostringstream script;
  script << "set terminal pngcairo noenhanced size 800,500 font ',10'\n"
         << "set output " << Quote(fs::absolute(png).string()) << "\n"
         << "set title 'Performance profile (Dolan-More), wall time'\n"
         << "set logscale x 2\nset xlabel 'tau (time / fastest successful)'\n"
         << "set ylabel 'fraction of problems solved'\nset yrange [0:1.05]\n"
         << "set key bottom right\nplot ";
  int i = 0;
  for (auto& [solver, text] : per_solver) {
    const std::string name = "profile" + std::to_string(i) + ".dat";
    data.emplace_back(name, text.str());
    script << (i++ ? ", " : "") << "'" << name << "' with steps lw 2 lc rgb '"
           << SolverColour(solver) << "' title " << Quote(solver);
  }
  script << "\n";
  RunGnuplot(script.str(), data);
}

}  // namespace bladepath::compare

namespace bladepath::compare {
namespace {

std::vector<std::vector<std::string>> ReadCsvRows(
    const std::string& path, std::vector<std::string>* header) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ls(l);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    return f;
  };
  std::getline(in, line);
  *header = split(line);
  while (std::getline(in, line)) rows.push_back(split(line));
  return rows;
}

int Column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw std::runtime_error("no column '" + name + "'");
}

}  // namespace

void PlotAlphaSweep(const std::string& sweep_csv, const std::string& title,
                    double paper_alpha, const std::string& png) {
  std::vector<std::string> header;
  const auto rows = ReadCsvRows(sweep_csv, &header);
  const int a = Column(header, "alpha"), e = Column(header, "energy"),
            kc = Column(header, "Kc"), st = Column(header, "status"),
            eq14 = Column(header, "alpha_eq14");
  std::ostringstream ok, failed;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& r : rows) {
    if (r[st] == "converged" && std::stod(r[kc]) >= 0) {
      lo = std::min(lo, std::stod(r[e]));
      hi = std::max(hi, std::stod(r[e]));
    }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double pad = 0.1 * std::max(hi - lo, 1e-3 * std::abs(hi));
  lo -= pad;
  hi += pad;
  for (const auto& r : rows) {
    const bool converged = r[st] == "converged" && std::stod(r[kc]) >= 0;
    // Failed runs are marked on the axis: their energies are off the scale.
    (converged ? ok : failed)
        << r[a] << ' ' << (converged ? r[e] : std::to_string(lo)) << ' '
        << r[kc] << '\n';
  }
  const double alpha14 = rows.empty() ? 0.0 : std::stod(rows[0][eq14]);
  std::ostringstream script;
  script << "set terminal pngcairo noenhanced size 800,560 font ',10'\n"
         << "set output " << Quote(fs::absolute(png).string()) << "\n"
         << "set title " << Quote(title) << "\n"
         << "set xlabel 'alpha'\nset ylabel 'E_l = energy (m^2)'\nset y2label "
            "'Kc (loops of Step two)'\n"
         << "set ytics nomirror\nset y2tics\nset xrange [-0.02:1.02]\n"
         << "set yrange [" << lo << ":" << hi
         << "]\nset key outside below noenhanced\n"
         << "set arrow 1 from " << alpha14 << ", graph 0 to " << alpha14
         << ", graph 1 nohead dt 2 lc rgb '#555555'\n"
         << "set label 1 'eq. 14 (ours)' at " << alpha14
         << ", graph 0.95 offset 0.5,0\n"
         << "set arrow 2 from " << paper_alpha << ", graph 0 to " << paper_alpha
         << ", graph 1 nohead dt 3 lc rgb '#aa3333'\n"
         << "set label 2 'paper' at " << paper_alpha
         << ", graph 0.88 offset 0.5,0 tc rgb '#aa3333'\n"
         << "plot 'ok.dat' using 1:2 with linespoints pt 7 lw 2 title 'E_l "
            "(converged)', "
         << "'ok.dat' using 1:3 axes x1y2 with linespoints pt 5 lw 2 title 'Kc "
            "(converged)', "
         << "'failed.dat' using 1:2 with points pt 6 ps 1.5 lc rgb 'red' "
            "title 'failed: loop cap, or Step two never ends (marked on the "
            "axis)'\n";
  // gnuplot needs at least one point per file.
  std::string okd = ok.str(), faild = failed.str();
  if (okd.empty()) okd = "nan nan nan\n";
  if (faild.empty()) faild = "nan nan nan\n";
  RunGnuplot(script.str(), {{"ok.dat", okd}, {"failed.dat", faild}});
}

void PlotTraceSnapshots(const Problem& problem, const std::string& trace_csv,
                        const std::string& png) {
  std::vector<std::string> header;
  const auto rows = ReadCsvRows(trace_csv, &header);
  const int k_col = Column(header, "K");
  const int x1 = Column(header, "x1");
  std::vector<std::pair<std::string, std::string>> data = {
      {"solid.dat", SolidWireframe(*problem.solid)}};
  std::ostringstream script;
  const int panels = static_cast<int>(rows.size());
  const int cols = std::min(panels, 4);
  const int lines = (panels + cols - 1) / cols;
  const BoundingBox& box = problem.solid->bounding_box();
  const Vec3 c = 0.5 * (box.min + box.max);
  const double h = 0.5 * (box.max - box.min).maxCoeff() * 1.05;
  script << "set terminal pngcairo size " << 380 * cols << "," << 360 * lines
         << " noenhanced font ',9'\nset output "
         << Quote(fs::absolute(png).string()) << "\n"
         << "set multiplot layout " << lines << "," << cols << " title "
         << Quote("nn_sa flow on part " + problem.name + " (Figure 7 analogue)")
         << "\n"
         << "set xrange [" << c.x() - h << ":" << c.x() + h << "]\n"
         << "set yrange [" << c.y() - h << ":" << c.y() + h << "]\n"
         << "set zrange [" << c.z() - h << ":" << c.z() + h << "]\n"
         << "set view 60,30\nset view equal xyz\nset ticslevel 0\nunset key\n";
  for (int r = 0; r < panels; ++r) {
    std::ostringstream path;
    for (size_t col = x1;
         col + 2 < rows[r].size() + 0 && col + 2 <= rows[r].size() - 1;
         col += 3) {
      path << rows[r][col] << ' ' << rows[r][col + 1] << ' ' << rows[r][col + 2]
           << '\n';
    }
    const std::string name = "snap" + std::to_string(r) + ".dat";
    data.emplace_back(name, path.str());
    script << "set title 'K = " << rows[r][k_col] << "'\n"
           << "splot 'solid.dat' with lines lc rgb '#b0b0b0' lw 0.5, '" << name
           << "' with linespoints lw 2 pt 7 ps 0.5 lc rgb '#0060c0'\n";
  }
  script << "unset multiplot\n";
  RunGnuplot(script.str(), data);
}

}  // namespace bladepath::compare
