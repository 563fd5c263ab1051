#include "problems/blade/blade_regions.h"

#include <algorithm>
#include <cmath>

namespace bladepath {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The surface point of section s, `side` 0 suction / 1 pressure, at fraction
// f of the side from the leading edge (f = 0) to the trailing edge (f = 1).
Vec3 SidePoint(const BladeLoftFace& loft, double s, int side, double f) {
  const double phi = side == 0 ? kPi * (1.0 - f) : kPi * (1.0 + f);
  return loft.SurfacePoint(phi, s);
}

// (max - min) / mean of the distances of a section's points from their mean.
double RadiusSpread(const BladeLoftFace& loft, double s) {
  constexpr int kPoints = 128;
  std::vector<Vec3> points;
  Vec3 mean = Vec3::Zero();
  for (int k = 0; k < kPoints; ++k) {
    points.push_back(loft.SurfacePoint(2 * kPi * k / kPoints, s));
    mean += points.back() / kPoints;
  }
  double lo = 1e300, hi = 0.0, sum = 0.0;
  for (const Vec3& p : points) {
    const double r = (p - mean).head<2>().norm();
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    sum += r / kPoints;
  }
  return (hi - lo) / sum;
}

}  // namespace

const BladeLoftFace& LoftOf(const Solid& solid, const std::string& field) {
  const BladeLoftFace* loft =
      solid.num_faces() > 0 ? dynamic_cast<const BladeLoftFace*>(&solid.face(0))
                            : nullptr;
  if (loft == nullptr) {
    throw InputError(field, "not a windio_blade solid (" + solid.type() + ")");
  }
  return *loft;
}

std::vector<BladeRegion> FindRegions(const BladeLoftFace& loft,
                                     const RegionOptions& options) {
  const BladeSurface& surface = loft.surface();
  // Root: sections circular within the tolerance, from s = 0 outwards, on a
  // grid of 1/1000 of the span.
  constexpr int kGrid = 1000;
  double s_root = 0.0;
  for (int i = 1; i <= kGrid; ++i) {
    const double s = double(i) / kGrid;
    if (RadiusSpread(loft, s) > options.root_tolerance) break;
    s_root = s;
  }
  double s_chord = 0.0, best = -1.0;
  for (int i = 0; i <= kGrid; ++i) {
    const double s = double(i) / kGrid;
    const double c = surface.SpanFrame(s).chord.v;
    if (c > best) best = c, s_chord = s;
  }
  const double s_tip = options.tip_start;
  if (!(s_root < s_chord && s_chord < s_tip && s_tip < 1.0)) {
    throw InputError(
        "--tip-start",
        "regions out of order: root ends at s = " + std::to_string(s_root) +
            ", largest chord at " + std::to_string(s_chord) +
            ", tip starts at " + std::to_string(s_tip));
  }
  return {{"root", 0.0, s_root},
          {"transition", s_root, s_chord},
          {"middle", s_chord, s_tip},
          {"tip", s_tip, 1.0}};
}

std::vector<SurfaceSection> SampleSections(const BladeLoftFace& loft, double s0,
                                           double s1, int spans, int points) {
  std::vector<SurfaceSection> sections;
  for (int j = 0; j < spans; ++j) {
    SurfaceSection section;
    section.s = s0 + (s1 - s0) * j / std::max(spans - 1, 1);
    for (int k = 0; k <= points; ++k) {
      const double f = double(k) / points;
      section.suction.push_back(SidePoint(loft, section.s, 0, f));
      section.pressure.push_back(SidePoint(loft, section.s, 1, f));
    }
    sections.push_back(std::move(section));
  }
  return sections;
}

}  // namespace bladepath
