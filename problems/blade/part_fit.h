#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/types.h"

namespace bladepath {

// Points sampled on a real blade surface, one section at a time, in the
// blade root frame (z along the pitch axis): the input of the fits below.
struct SurfaceSection {
  double s = 0.0;  // windIO non-dimensional span
  std::vector<Vec3> suction,
      pressure;  // each side from leading to trailing edge
};

// One of the paper's idealised parts fitted to a span range of a real blade,
// as a `quadrics` solid (any position and orientation), with its fit error:
// the distance from every sample point to the fitted solid's boundary.
struct FittedPart {
  std::string part;       // root, middle or tip
  std::string shape;      // what was fitted, e.g. "cylinder"
  nlohmann::json solid;   // problem-file solid object (type quadrics)
  nlohmann::json fitted;  // the fitted parameters, for people
  double max_error = 0.0, rms_error = 0.0;  // m
  int samples = 0;
};

// Root: a circular cylinder along z (least-squares circle through every
// point), closed by the planes of the lowest and highest section.
FittedPart FitRootCylinder(const std::vector<SurfaceSection>& sections);

// Middle band: the paper's solid with convex and concave faces. Each side is
// a circular cylinder along z fitted to its points (the suction side bounds
// the solid from outside, convex; the pressure side is concave where its
// circle's centre lies on the far side of the section, convex otherwise:
// `fitted.pressure_form` says which), closed by planes across the chord at
// the leading and trailing edges and by the end sections' planes.
FittedPart FitMiddleBand(const std::vector<SurfaceSection>& sections);

// Tip: an elliptic cone (1 - (z - z0)/h)^2 = (u/a)^2 + (v/b)^2 in the
// sections' mean principal axes (u along the chord) about their mean centre,
// a and b tapering linearly to a common apex z0 + h fitted to the sections'
// extents; closed by the end sections' planes. Throws InputError("sections")
// if the sections do not taper.
FittedPart FitTipCone(const std::vector<SurfaceSection>& sections);

}  // namespace bladepath
