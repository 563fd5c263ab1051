#pragma once

#include <string>
#include <vector>

namespace bladepath {

// A blade's outer shape as a windIO file gives it, in one form for windIO 1.x
// and 2.x: the reader (problems/blade/windio.h) fills it, converting units, and
// the lofted surface (problems/blade/blade_loft.h) interpolates it. Span
// positions are windIO's non-dimensional span s in [0, 1] along the reference
// axis.

// A quantity sampled along the span: values[i] at grid[i], grid strictly
// increasing from 0 to 1 (windIO's {grid, values} pairs; the reader rejects
// repeated grid points, windIO's steps, which have no place in a smooth
// outer shape and which no reference blade has).
struct SpanCurve {
  std::vector<double> grid;
  std::vector<double> values;
};

// One airfoil of the file's library, in chord-normalised coordinates as given
// (except a leading edge the reader re-fits as a resampling artefact, see
// docs/blades.md):
// x from the trailing edge (x = 1) over the suction side to the leading edge
// (x = 0) and back over the pressure side, y towards the suction side (the
// reader puts the points in this order whatever order the file uses).
struct AirfoilShape {
  std::string name;
  double relative_thickness = 0.0;  // t/c
  std::vector<double> x;
  std::vector<double> y;
};

struct BladeOuterShape {
  std::string source;    // file path, for messages
  int windio_major = 0;  // 1 or 2

  std::vector<AirfoilShape> airfoils;  // the airfoils the blade uses

  // Which airfoil sits where: airfoil_names[i] (an entry of `airfoils`) at
  // span airfoil_span[i] (1.x airfoil_position; 2.x airfoils[] with
  // spanwise_position).
  std::vector<double> airfoil_span;
  std::vector<std::string> airfoil_names;

  SpanCurve chord;       // m
  SpanCurve twist;       // rad (1.x gives radians, 2.0 degrees: converted)
  SpanCurve pitch_axis;  // chord fraction of the pitch axis from the
                         // leading edge (2.x: section_offset_y / chord)
  // Chord-normal offset of the section from the reference axis as a chord
  // fraction, towards the suction side (2.x: section_offset_x / chord);
  // empty if the file has none (1.x never has).
  SpanCurve normal_offset;
  SpanCurve rthick;  // relative thickness t/c; empty if the file has none
  SpanCurve ref_x, ref_y, ref_z;  // reference axis, m (prebend, sweep, span)
};

}  // namespace bladepath
