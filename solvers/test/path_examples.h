#pragma once
// The test problems of the solver conformance suite (after Drake's
// solvers/test/): each example is a problem with its best-known optimum
// energy and where that value comes from, and a cylinder whose side face
// returns NaN on a wedge the path must cross. Header-only so that any
// tests/*_test.cc can include it.

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "problems/face.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/solid.h"
#include "tests/test_util.h"

namespace bladepath::testing {

struct PathExample {
  std::string name;  // [A-Za-z0-9_]: also the test name's suffix
  Problem problem;
  double optimum_energy = std::numeric_limits<double>::quiet_NaN();
  std::string optimum_source;  // "closed form" or the committed file
  bool closed_form = false;
  // The optimum stays on one smooth face (a cylinder's side, the cone's):
  // its basin is clear, with no discrete choice of faces to search.
  bool one_face = false;
};

// The lowest energy of a converged, feasible run of `problem` in a
// committed runs CSV (bladepath compare's runs.csv format: problem, solver,
// repeat, status, energy, ...); feasible to 1e-9 m, and on the surface too
// if `on_surface`. Throws std::runtime_error if the file or the row is
// missing.
inline double CommittedBestEnergy(const std::string& csv_rel,
                                  const std::string& problem,
                                  bool on_surface = false) {
  std::ifstream in(SourcePath(csv_rel));
  if (!in) throw std::runtime_error("cannot read " + csv_rel);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  auto column = [&](const std::string& name) {
    for (size_t k = 0; k < header.size(); ++k) {
      if (header[k] == name) return k;
    }
    throw std::runtime_error(csv_rel + ": no column " + name);
  };
  const size_t c_problem = column("problem"), c_status = column("status"),
               c_energy = column("energy"),
               c_penetration = column("max_penetration"),
               c_gap = column("max_surface_gap");
  double best = std::numeric_limits<double>::infinity();
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != header.size() || cells[c_problem] != problem ||
        (cells[c_status] != "converged" && cells[c_status] != "acceptable")) {
      continue;
    }
    // A run that ends inside (or off the surface of an on_surface problem)
    // is no optimum, whatever its status: the shared metrics decide.
    if (std::stod(cells[c_penetration]) > 1e-9 ||
        (on_surface && std::stod(cells[c_gap]) > 1e-9)) {
      continue;
    }
    best = std::min(best, std::stod(cells[c_energy]));
  }
  if (!std::isfinite(best)) {
    throw std::runtime_error(csv_rel + ": no converged run of " + problem);
  }
  return best;
}

// The names of ConformanceExample's examples, in a fixed order.
inline std::vector<std::string> ConformanceExampleNames() {
  return {"cylinder_0p30pi_outside", "cylinder_m0p70pi_on_surface",
          "cylinder_0p95pi_outside", "cylinder_0p95pi_on_surface",
          "elliptic_cone_tip",       "middle",
          "middle_flatback",         "middle_detour_on_surface"};
}

// A closed-form cylinder (test_util.h's CylinderProblemJson): the discrete
// helix E* = CylinderOptimalEnergy is the optimum of both modes, since it
// lies on the side and the on-surface set is part of the outside one.
inline PathExample CylinderExample(const std::string& name, double dtheta,
                                   double dz, int waypoints,
                                   const std::string& feasibility) {
  const double radius = 0.95;
  PathExample e;
  e.name = name;
  e.problem = ParseProblem(
      CylinderProblemJson(radius, dtheta, dz, waypoints, feasibility));
  e.optimum_energy = CylinderOptimalEnergy(radius, dtheta, dz, waypoints);
  e.optimum_source = "closed form (CylinderOptimalEnergy)";
  e.closed_form = true;
  e.one_face = true;
  return e;
}

// A problem file with its optimum from a committed runs CSV.
inline PathExample FileExample(const std::string& name, const std::string& file,
                               const std::string& csv_rel) {
  PathExample e;
  e.name = name;
  e.problem = LoadProblem(SourcePath(file));
  e.optimum_energy =
      CommittedBestEnergy(csv_rel, e.problem.name,
                          e.problem.feasibility == Feasibility::kOnSurface);
  e.optimum_source = csv_rel + " (" + e.problem.name + ")";
  return e;
}

// Throws std::invalid_argument for a name not in ConformanceExampleNames.
inline PathExample ConformanceExample(const std::string& name) {
  constexpr double kPi = 3.14159265358979323846;
  const std::string baseline = "tests/regression/baseline.csv";
  if (name == "cylinder_0p30pi_outside") {
    return CylinderExample(name, 0.3 * kPi, 1.0, 12, "outside");
  }
  if (name == "cylinder_m0p70pi_on_surface") {
    return CylinderExample(name, -0.7 * kPi, 2.0, 20, "on_surface");
  }
  // Near antipodal: the straight line runs near the axis, and the short
  // way round is a narrow choice.
  if (name == "cylinder_0p95pi_outside") {
    return CylinderExample(name, 0.95 * kPi, 2.0, 25, "outside");
  }
  if (name == "cylinder_0p95pi_on_surface") {
    return CylinderExample(name, 0.95 * kPi, 2.0, 25, "on_surface");
  }
  if (name == "elliptic_cone_tip") {
    PathExample e = FileExample(name, "problems/tip.json", baseline);
    e.one_face = true;
    return e;
  }
  if (name == "middle") {
    return FileExample(name, "problems/middle.json", baseline);
  }
  // Not in the regression suite: its optimum comes from the parts results.
  if (name == "middle_flatback") {
    return FileExample(name, "problems/extra/middle-flatback.json",
                       "results/parts/runs.csv");
  }
  if (name == "middle_detour_on_surface") {
    return FileExample(name, "problems/extra/middle-detour.json", baseline);
  }
  throw std::invalid_argument("no conformance example " + name);
}

// Which of a face's answers turn NaN inside the wedge.
enum class NanPart { kValue, kGradient, kEverything };

inline const char* NanPartName(NanPart part) {
  switch (part) {
    case NanPart::kValue:
      return "value";
    case NanPart::kGradient:
      return "gradient";
    case NanPart::kEverything:
      return "everything";
  }
  return "unknown";
}

// Another solid's face that answers NaN for points whose polar angle about
// the z axis lies in (angle_lo, angle_hi), and as that face elsewhere.
class NanWedgeFace final : public Face {
 public:
  NanWedgeFace(std::shared_ptr<const Solid> base, int m, NanPart part,
               double angle_lo, double angle_hi)
      : Face(base->face(m).name()),
        base_(std::move(base)),
        face_(&base_->face(m)),
        part_(part),
        angle_lo_(angle_lo),
        angle_hi_(angle_hi) {}

  double Value(const Vec3& p) const override {
    return Broken(p, NanPart::kValue) ? kNan : face_->Value(p);
  }
  Vec3 Gradient(const Vec3& p) const override {
    return Broken(p, NanPart::kGradient) ? Vec3::Constant(kNan)
                                         : face_->Gradient(p);
  }
  Mat3 Hessian(const Vec3& p) const override {
    return Broken(p, NanPart::kGradient) ? Mat3::Constant(kNan)
                                         : face_->Hessian(p);
  }
  bool NearestSurfacePoint(const Vec3& p, Vec3* nearest) const override {
    if (!Broken(p, NanPart::kEverything)) {
      return face_->NearestSurfacePoint(p, nearest);
    }
    *nearest = Vec3::Constant(kNan);
    return true;
  }
  std::vector<Vec3> SurfaceStationaryPoints(const Vec3& p) const override {
    if (!Broken(p, NanPart::kEverything)) {
      return face_->SurfaceStationaryPoints(p);
    }
    return {Vec3::Constant(kNan)};
  }

 private:
  static constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

  // kEverything breaks every answer; kValue and kGradient only their own
  // (the Hessian goes with the gradient).
  bool Broken(const Vec3& p, NanPart answer) const {
    if (part_ != NanPart::kEverything && part_ != answer) return false;
    const double angle = std::atan2(p.y(), p.x());
    return angle > angle_lo_ && angle < angle_hi_;
  }

  std::shared_ptr<const Solid> base_;  // keeps face_ alive
  const Face* face_;
  NanPart part_;
  double angle_lo_, angle_hi_;
};

// The cylinder of CylinderProblemJson from angle 0 to 0.8 pi (outside or
// on_surface) with its side face answering NaN for polar angles in
// (0.3 pi, 0.5 pi): the straight start, the surface path and the optimum
// all cross that wedge, while start and goal lie outside it.
inline Problem NanWedgeCylinder(NanPart part, const std::string& feasibility) {
  constexpr double kPi = 3.14159265358979323846;
  Problem p =
      ParseProblem(CylinderProblemJson(0.95, 0.8 * kPi, 1.5, 15, feasibility));
  std::vector<std::unique_ptr<Face>> faces;
  for (int m = 0; m < p.solid->num_faces(); ++m) {
    if (p.solid->face(m).name() == "side") {
      faces.push_back(std::make_unique<NanWedgeFace>(p.solid, m, part,
                                                     0.3 * kPi, 0.5 * kPi));
    } else {
      faces.push_back(std::make_unique<NanWedgeFace>(
          p.solid, m, part, 0.0, 0.0));  // an empty wedge: the face as is
    }
  }
  p.solid = std::make_shared<const Solid>(
      "cylinder_nan_wedge", std::move(faces), p.solid->bounding_box(),
      p.solid->parameters());
  p.name = std::string("cylinder-nan-") + NanPartName(part);
  return p;
}

}  // namespace bladepath::testing
