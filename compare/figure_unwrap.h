#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/robot.h"
#include "problems/solid.h"

namespace bladepath::compare {

// The lofted blade unwrapped: a surface point's span s and chordwise arc
// length u, measured in its section from the trailing edge over the suction
// side (u = 0) round the leading edge to the pressure side's trailing edge
// (u = side_length), then across the blunt trailing-edge segment back to
// u = period = side_length + gap. Sections are planar and placed
// isometrically, so u is the arc length on the blade itself.
class BladeUnwrap {
 public:
  explicit BladeUnwrap(const BladeLoftFace& loft) : loft_(loft) {}

  struct Section {
    double s = 0.0;
    double leading_edge = 0.0;       // u of phi = pi
    double side_length = 0.0;        // u of phi = 2 pi
    double period = 0.0;             // side_length + trailing-edge gap
    std::vector<double> cumulative;  // u at phi = 2 pi i / kSteps
  };
  static constexpr int kSteps = 4096;
  Section SectionAt(double s) const;
  // u of the side point at phi in a section.
  static double ArcAt(const Section& section, double phi);

  // (u, s) of any point: its section span and the in-plane nearest point.
  Eigen::Vector2d Locate(const Vec3& p) const;
  // A path's points, u shifted by whole periods so that consecutive points
  // never jump by more than half a period (a path round the trailing edge
  // continues past u = 0 or u = period).
  std::vector<Eigen::Vector2d> LocatePath(
      const Eigen::Ref<const Path>& path) const;

  const BladeLoftFace& loft() const { return loft_; }

 private:
  const BladeLoftFace& loft_;
};

// The loft of a windio_blade solid and its span [s0, s1]; nullptr if the
// solid is not one.
const BladeLoftFace* BladeLoftOf(const Solid& solid, double* s0, double* s1);

// The largest |principal curvature| (1/m) at side points of a lattice of
// `spans` stations over [s0, s1] and `points` values of phi in (0, 2 pi);
// rows by span. With a robot, whether the foot cannot seal there: to first
// order the surface leaves the foot's tangent plane by kappa r^2 / 2 within
// its radius r.
struct CurvatureSample {
  double s = 0.0, phi = 0.0, u = 0.0, kappa = 0.0;
  bool forbidden = false;
};
std::vector<std::vector<CurvatureSample>> CurvatureGrid(
    const BladeUnwrap& unwrap, double s0, double s1, int spans, int points,
    const std::optional<Robot>& robot);

// Whether a foot of `robot` cannot seal where the largest |curvature| is
// kappa (first order: kappa r^2 / 2 > tolerance).
bool FootForbidden(const Robot& robot, double kappa);

}  // namespace bladepath::compare
