#include "compare/figure_style.h"

#include <algorithm>
#include <cstdio>

#include "problems/metrics.h"

namespace bladepath::compare {

namespace {

struct Entry {
  const char* label;
  const char* colour;
};
// Okabe-Ito colours, distinct for colour-blind readers; a variant of a
// solver gets a shade of its colour. The order is the drawing order.
constexpr Entry kTable[] = {
    {"ipopt", "#0072b2"},
    {"ipopt-alone", "#56b4e9"},
    {"ceres", "#d55e00"},
    {"ceres-alone", "#e69f00"},
    {"nn_sa", "#009e73"},
    {"nn_sa-quick", "#7fcdbb"},
    {"nn_sa-rk4-step0.05", "#2c7f5f"},
    {"ceres_energy", "#cc79a7"},
    {"straight", "#555555"},
    {"straight-capped", "#999999"},
};
constexpr int kTableSize = sizeof(kTable) / sizeof(kTable[0]);

// The table's row of a label, else of its solver, else kTableSize.
int Row(const std::string& label) {
  for (const std::string& key : {label, label.substr(0, label.find('-'))}) {
    for (int i = 0; i < kTableSize; ++i) {
      if (key == kTable[i].label) return i;
    }
  }
  return kTableSize;
}

}  // namespace

std::string SolverColour(const std::string& label) {
  const int row = Row(label);
  return row < kTableSize ? kTable[row].colour : "#000000";
}

std::vector<PathInput> InDrawingOrder(std::vector<PathInput> paths) {
  std::stable_sort(paths.begin(), paths.end(),
                   [](const PathInput& a, const PathInput& b) {
                     return Row(a.label) < Row(b.label);
                   });
  return paths;
}

std::string FormatMetres(double m) {
  char buf[32];
  if (m != 0.0 && (m < 1e-4 || m >= 1e3)) {
    std::snprintf(buf, sizeof buf, "%.1e m", m);
  } else if (m != 0.0 && m < 0.1) {
    std::snprintf(buf, sizeof buf, "%.2g mm", m * 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%.2g m", m);
  }
  return buf;
}

std::vector<PathStyle> StylePaths(const Solid& solid,
                                  const std::vector<PathInput>& paths) {
  std::vector<PathStyle> out;
  for (size_t i = 0; i < paths.size(); ++i) {
    PathStyle s;
    s.label = paths[i].label;
    s.colour = SolverColour(s.label);
    s.max_penetration = ComputeMetrics(solid, paths[i].path).max_penetration;
    s.infeasible = s.max_penetration > kFeasibilityTolerance;
    for (size_t j = 0; j < i && s.overlaps < 0; ++j) {
      if (paths[j].path.rows() != paths[i].path.rows()) continue;
      const double d = LargestWaypointDistance(paths[i].path, paths[j].path);
      if (d <= kOverlapDistance) {
        s.overlaps = static_cast<int>(j);
        s.overlap_distance = d;
      }
    }
    s.legend = s.label;
    if (s.infeasible) {
      s.legend += " INFEASIBLE, " + FormatMetres(s.max_penetration) + " deep";
    }
    if (s.overlaps >= 0) {
      s.legend += " (under " + paths[s.overlaps].label + ", max " +
                  FormatMetres(s.overlap_distance) + " apart)";
    }
    out.push_back(s);
  }
  // A path that lies on an earlier one is drawn thin on top of it, the
  // earlier one wide, so both show.
  for (PathStyle& s : out) {
    if (s.overlaps < 0) continue;
    out[s.overlaps].line_width = 5.0;
    s.line_width = 1.5;
  }
  return out;
}

}  // namespace bladepath::compare

namespace bladepath::compare {

std::string GnuplotQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace bladepath::compare
