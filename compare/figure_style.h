#pragma once

#include <string>
#include <vector>

#include "problems/solid.h"
#include "problems/types.h"

namespace bladepath::compare {

// The one table of solver colours every figure uses (gnuplot '#rrggbb'): a
// suite label (e.g. "ipopt-alone") first, then its solver (the label up to
// its first '-'), else black.
std::string SolverColour(const std::string& label);

// Two paths closer than this everywhere (max waypoint distance, m) are drawn
// as one: the later one's legend names the earlier.
inline constexpr double kOverlapDistance = 1e-3;

struct PathInput {
  std::string label;
  Path path;
};

// The paths sorted by the table's order of solvers (ipopt first), labels
// not in it last in their given order, so every figure draws them alike.
std::vector<PathInput> InDrawingOrder(std::vector<PathInput> paths);

// How one path is drawn, from its waypoints alone: its colour, dashed when
// the shared metrics' max_penetration exceeds kFeasibilityTolerance, and the
// legend that says so and which earlier path it lies under.
struct PathStyle {
  std::string label;
  std::string colour;
  double max_penetration = 0.0;
  bool infeasible = false;
  int overlaps = -1;              // index of the earlier path it lies on
  double overlap_distance = 0.0;  // m, max waypoint distance to it
  double line_width = 2.0;
  std::string legend;
};
std::vector<PathStyle> StylePaths(const Solid& solid,
                                  const std::vector<PathInput>& paths);

// A distance for a legend, 2 significant digits: "2.3e-13 m" below 0.1 mm,
// "4.1 mm" below 0.1 m, else "0.16 m".
std::string FormatMetres(double m);

}  // namespace bladepath::compare

namespace bladepath::compare {

// s as a gnuplot single-quoted string.
std::string GnuplotQuote(const std::string& s);

}  // namespace bladepath::compare
