#pragma once

#include <string>
#include <utility>
#include <vector>

#include "compare/figure_style.h"
#include "problems/problem.h"

namespace bladepath::compare {

// Outline of a solid for plots: rings at several span heights and lines
// along the span, found by ray casting from the bounding box's axis (exact
// for sections that are star-shaped about it, as all default parts are).
// gnuplot data: x y z per line, blank lines between polylines.
std::string SolidWireframe(const Solid& solid, int rings = 9, int rays = 72);
// The same between heights z0 and z1 (clipped to the bounding box).
std::string SolidWireframe(const Solid& solid, double z0, double z1, int rings,
                           int rays);

using LabelledPath = PathInput;

// Runs gnuplot (pngcairo) on a script; data files live in a temporary
// directory removed afterwards. Throws if gnuplot fails.
void RunGnuplot(
    const std::string& script,
    const std::vector<std::pair<std::string, std::string>>& data_files);

// 3D views of the solid with each path (the analogue of the paper's Figs
// 6-8) and the view along the span, cropped to the paths' span band, each
// path drawn as figure_style.h says.
void PlotPaths(const Problem& problem, const std::vector<LabelledPath>& paths,
               const std::string& png);

// The blade unwrapped (windio_blade problems only; figure_unwrap.h): span
// against arc length round the section, the largest |curvature| as a
// colour map, edges and sides marked, the paths (figure_style.h) and, with
// a robot, the foot's forbidden zones.
void PlotUnwrapped(const Problem& problem, const std::vector<PathInput>& paths,
                   const std::string& png);

// Dolan-More performance profile from time_profile.csv.
void PlotProfile(const std::string& profile_csv, const std::string& png);

}  // namespace bladepath::compare

namespace bladepath::compare {

// Figure 9 analogue: energy E_l and Kc against alpha from an
// nn-sa-alpha-sweep CSV, with eq. 14's alpha and the paper's preset marked.
void PlotAlphaSweep(const std::string& sweep_csv, const std::string& title,
                    double paper_alpha, const std::string& png);

// Figure 7 analogue: the path at each loop recorded in an nn_sa trace CSV
// (columns K, ..., x1, y1, z1, ..., xN, yN, zN), one panel per row.
void PlotTraceSnapshots(const Problem& problem, const std::string& trace_csv,
                        const std::string& png);

}  // namespace bladepath::compare
