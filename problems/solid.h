#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/face.h"

namespace bladepath {

struct BoundingBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  double Diagonal() const { return (max - min).norm(); }
};

struct CurvatureRange {
  double k_min = 0.0;
  double k_max = 0.0;
  int samples = 0;  // boundary points the range was taken over
  Vec3 at_min = Vec3::Zero(), at_max = Vec3::Zero();  // where they lie
};

// Below this |grad F| a point counts as singular (a cylinder's axis, a
// cone's apex): the estimate below divides by it instead.
inline constexpr double kMinFaceGradient = 1e-12;

// F / |grad F|: a face's signed distance to first order (exact for planes),
// positive on the solid's side. Any face type, through Value and Gradient.
double SignedDistanceEstimate(const Face& face, const Vec3& p);

// A solid S = { p : F_m(p) > 0 for every face m } (the seed's convention).
class Solid {
 public:
  Solid(std::string type, std::vector<std::unique_ptr<Face>> faces,
        const BoundingBox& box, nlohmann::json parameters);

  const std::string& type() const { return type_; }
  int num_faces() const { return static_cast<int>(faces_.size()); }
  const Face& face(int m) const { return *faces_[m]; }
  const BoundingBox& bounding_box() const { return box_; }
  // The parameters as given in the problem file ("solid" object).
  const nlohmann::json& parameters() const { return parameters_; }

  // Every F_m(p) > 0.
  bool Inside(const Vec3& p) const;
  // Euclidean depth of p inside S; 0 if p is not inside.
  double Penetration(const Vec3& p) const;
  // Euclidean distance from p to the boundary of S, inside or outside.
  double BoundaryDistance(const Vec3& p) const;
  // Index of the face whose surface is nearest to p among faces that bound S
  // near p (for face assignment in solvers).
  int NearestFace(const Vec3& p) const;

  // Boundary primitives for solvers and their searches (solid_boundary.cc),
  // for any face type. The nearest point to p on the part of some face's
  // surface that bounds S; false if no face has one.
  bool NearestBoundaryPoint(const Vec3& p, Vec3* nearest) const;
  // Distance t >= 0 along unit direction u from p to the first point that is
  // not inside S (0 if p is not inside; +inf if the ray never leaves it).
  // Exact roots for quadric faces, march and bisection otherwise.
  double ExitDistance(const Vec3& p, const Vec3& u) const;
  // An inside point onto its nearest boundary point, just outside S;
  // points not inside are returned unchanged.
  Vec3 ProjectOutside(const Vec3& p) const;
  // Any point onto the nearest point of the boundary of S (alternating
  // projections where that point is on an edge).
  Vec3 ProjectOntoBoundary(const Vec3& p) const;

  // k_min, k_max of face m over the part of it that bounds S; sampled on the
  // face's curvature lattice if it has one, else on its own surface grid
  // (off its seam), else on box points projected onto it; deterministic and
  // cached.
  const CurvatureRange& FaceCurvatureRange(int m) const;

  // The solid as a `quadrics` JSON object; throws if a face is not a quadric.
  nlohmann::json AsQuadricsJson() const;

 private:
  double OutsideDistance(const Vec3& p) const;
  // x satisfies every face but `except` up to round-off.
  bool OnSolid(const Vec3& x, int except) const;

  std::string type_;
  std::vector<std::unique_ptr<Face>> faces_;
  BoundingBox box_;
  nlohmann::json parameters_;
  mutable std::vector<CurvatureRange> curvature_cache_;
};

// Builds a solid from its problem-file object through the solid-type
// registry (problems/solid_registry.cc); `field` prefixes errors, and an
// unknown type names `field`.type and lists the registered types. Files a
// solid names (windio_blade) are relative to `base_dir` if not empty.
std::shared_ptr<const Solid> MakeSolid(const nlohmann::json& j,
                                       const std::string& field = "solid",
                                       const std::string& base_dir = "");

}  // namespace bladepath
