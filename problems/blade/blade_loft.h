#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "problems/blade/blade_surface.h"
#include "problems/face.h"

namespace bladepath {

// The lofted blade surface as a face (docs/blades.md, "Lofted surface").
// F(p) is the signed distance from p to the closed section curve within the
// section plane through p, s(p) (BladeSurface::SectionSpan: the plane z = p_z
// for windIO 1.x, the plane normal to the reference axis for 2.x): positive
// inside. Its zero set is the lofted surface; F is smooth wherever the
// in-plane nearest point is unique and not a trailing-edge corner (there it
// is C1), and its value, gradient and Hessian are exact derivatives of that
// definition (implicit differentiation of the in-plane nearest point and of
// s(p), chained through the in-plane coordinates).
class BladeLoftFace final : public Face {
 public:
  BladeLoftFace(std::string name, std::shared_ptr<const BladeSurface> surface);

  double Value(const Vec3& p) const override;
  Vec3 Gradient(const Vec3& p) const override;
  Mat3 Hessian(const Vec3& p) const override;
  // Nearest point of the surface over s in [s_min, s_max] (the data span and
  // a small margin), by Newton on (phi, s) or on the trailing-edge strip.
  bool NearestSurfacePoint(const Vec3& p, Vec3* nearest) const override;
  std::vector<Vec3> SurfaceStationaryPoints(const Vec3& p) const override;
  // u = phi at every knot (or every 2nd, 4th, .. where the widest section
  // allows `spacing`), v = s at even steps in z over [lo.z, hi.z] within
  // the surface's span, as far apart as the knots on the widest section;
  // periodic in u across the trailing-edge segment.
  std::unique_ptr<SurfaceGrid> SampleGrid(const Vec3& lo, const Vec3& hi,
                                          double spacing) const override;
  // The default CurvatureLattice (problems/blade/blade_curvature.h) over the
  // stations whose sections can reach into the box's z range.
  std::vector<Vec3> CurvatureSamples(const Vec3& lo,
                                     const Vec3& hi) const override;

  const BladeSurface& surface() const { return *surface_; }
  // The surface point of section s at phi (0 trailing edge, suction side,
  // pi leading edge, pressure side, 2 pi trailing edge).
  Vec3 SurfacePoint(double phi, double s) const;

  // Where a point's in-plane nearest point lies.
  enum class Kind { kSide, kSegment, kCornerSuction, kCornerPressure };
  struct InPlane {
    Kind kind = Kind::kSide;
    double t = 0.0;     // phi on the side, tau in [0, 1] on the segment
    double dist = 0.0;  // unsigned in-plane distance
  };
  InPlane NearestInPlane(const Eigen::Vector2d& q, double s) const;
  InPlane NearestInPlane(const Eigen::Vector2d& q,
                         const BladeSurface::Frame& frame) const;

 private:
  struct Jet {
    double f = 0.0;
    Vec3 g = Vec3::Zero();
    Mat3 h = Mat3::Zero();
    // The section span of p and p's in-plane nearest point there, which
    // Starts would compute again for the same p.
    double span = 0.0;
    InPlane hit;
  };
  const Jet& Evaluate(const Vec3& p) const;
  // The jet Evaluate keeps for p in this thread, if it still does.
  const Jet* Cached(const Vec3& p) const;
  Jet Compute(const Vec3& p) const;
  Jet ComputeTilted(const Vec3& p) const;
  // The in-plane signed distance d(q, s) and its (q, s) derivatives.
  struct PlaneJet {
    double f = 0.0, f_s = 0.0, f_ss = 0.0;
    Eigen::Vector2d f_q = Eigen::Vector2d::Zero(),
                    f_qs = Eigen::Vector2d::Zero();
    Eigen::Matrix2d f_qq = Eigen::Matrix2d::Zero();
  };
  // `hit` is NearestInPlane(q, frame).
  PlaneJet ComputeInPlane(const Eigen::Vector2d& q,
                          const BladeSurface::Frame& frame,
                          const InPlane& hit) const;

  struct Candidate {
    bool strip = false;  // the trailing-edge strip (a = tau) or side (a = phi)
    double a = 0.0, s = 0.0;
    double dist2 = 0.0;
  };
  Candidate Minimise(const Vec3& p, Candidate start) const;
  std::vector<Candidate> Starts(const Vec3& p) const;
  Vec3 CandidatePoint(const Candidate& c) const;

  std::shared_ptr<const BladeSurface> surface_;
  // Distinct for every face ever made: the jet cache's key, which a face
  // built at a freed face's address must not match.
  const unsigned long long id_;
  // Coarse samples for Newton starts: station j, points of knots 0, 2, ..,
  // kKnots and three trailing-edge strip points.
  static constexpr int kGridSide = BladeSurface::kKnots / 2 + 1;
  static constexpr int kGridPerStation = kGridSide + 3;
  std::vector<Vec3> grid_;
  std::vector<std::pair<double, double>> grid_z_;  // each station's z range
};

}  // namespace bladepath
