#include "solvers/ipopt/face_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/search/resample.h"

namespace bladepath::ipopt {

namespace {

// Distances below this fraction of the part's size count as "on a surface".
constexpr double kOnSurface = 1e-8;
// Multipliers (as forces |lambda| |grad F|) below this fraction of the largest
// energy gradient count as zero.
constexpr double kForceZero = 1e-6;
// "on_surface" guards F_k >= 0 are only posed for faces this close (as a
// fraction of the part's size); a waypoint that ends up beyond a face
// without a guard triggers another round, which then has that guard.
constexpr double kGuardMargin = 0.05;

Vec3 EnergyGradient(const Eigen::Ref<const Path>& path, int i) {
  const Vec3 p = path.row(i).transpose();
  const Vec3 prev = path.row(i - 1).transpose();
  const Vec3 next = path.row(i + 1).transpose();
  return 2.0 * (2.0 * p - prev - next);
}

double MaxEnergyGradient(const Eigen::Ref<const Path>& path) {
  double g = 0.0;
  for (int i = 1; i + 1 < path.rows(); ++i) {
    g = std::max(g, EnergyGradient(path, i).norm());
  }
  return g;
}

int MostOutsideFace(const Solid& solid, const Vec3& p, double* distance) {
  int best = 0;
  double best_s = std::numeric_limits<double>::infinity();
  for (int k = 0; k < solid.num_faces(); ++k) {
    const double s = SignedDistanceEstimate(solid.face(k), p);
    if (s < best_s) {
      best_s = s;
      best = k;
    }
  }
  if (distance != nullptr) *distance = best_s;
  return best;
}

// Outside mode: a face other than m that the waypoint may switch to without
// leaving the feasible set, and along which the energy can still decrease:
// one it is strictly outside of, or (at an edge) one the descent direction
// leaves. -1 if none.
int SwitchTarget(const Solid& solid, int m, const Vec3& p, const Vec3& descent,
                 double eps) {
  int outside = -1, edge = -1;
  double outside_s = -eps, edge_cos = -1e-3;
  const double descent_norm = descent.norm();
  for (int k = 0; k < solid.num_faces(); ++k) {
    if (k == m) continue;
    const Face& face = solid.face(k);
    const double s = SignedDistanceEstimate(face, p);
    if (s < outside_s) {
      outside_s = s;
      outside = k;
    } else if (s <= eps && descent_norm > 0.0) {
      const Vec3 g = face.Gradient(p);
      const double c = g.dot(descent) / (g.norm() * descent_norm);
      if (c < edge_cos) {
        edge_cos = c;
        edge = k;
      }
    }
  }
  return outside >= 0 ? outside : edge;
}

}  // namespace

std::vector<ConstraintRow> BuildRows(const Solid& solid,
                                     const FaceAssignment& assignment,
                                     Feasibility feasibility,
                                     const Eigen::Ref<const Path>& path) {
  std::vector<ConstraintRow> rows;
  const int n = static_cast<int>(assignment.size());
  const bool on_surface = feasibility == Feasibility::kOnSurface;
  const double guard_margin = kGuardMargin * solid.bounding_box().Diagonal();
  rows.reserve(n - 2);
  for (int i = 1; i + 1 < n; ++i) {
    const WaypointFace& a = assignment[i];
    ConstraintRow row;
    row.waypoint = i;
    row.face = a.face;
    row.kind = (on_surface || a.held) ? ConstraintRow::Kind::kEqual
                                      : ConstraintRow::Kind::kAtMost;
    rows.push_back(row);
    if (!on_surface) continue;
    const Vec3 p = path.row(i).transpose();
    for (int k = 0; k < solid.num_faces(); ++k) {
      if (k == a.face ||
          SignedDistanceEstimate(solid.face(k), p) > guard_margin) {
        continue;
      }
      rows.push_back({i, k, ConstraintRow::Kind::kAtLeast});
    }
  }
  return rows;
}

FaceAssignment AssignFromPath(const Solid& solid,
                              const Eigen::Ref<const Path>& path,
                              Feasibility feasibility) {
  const int n = static_cast<int>(path.rows());
  const double eps = kOnSurface * solid.bounding_box().Diagonal();
  FaceAssignment assignment(n);
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = path.row(i).transpose();
    double s = 0.0;
    const int most_outside = MostOutsideFace(solid, p, &s);
    WaypointFace& a = assignment[i];
    if (feasibility == Feasibility::kOnSurface || s > eps) {
      a.face = solid.NearestFace(p);
      a.held = true;
    } else if (s >= -eps) {
      // On face m: held only if the energy pulls it into the solid, else
      // it starts free to leave (saves a round of re-assignment).
      a.face = most_outside;
      a.held = EnergyGradient(path, i).dot(solid.face(a.face).Gradient(p)) < 0;
    } else {
      a.face = most_outside;
      a.held = false;
    }
  }
  return assignment;
}

int UpdateAssignment(const Solid& solid, Feasibility feasibility,
                     const Eigen::Ref<const Path>& path,
                     const std::vector<ConstraintRow>& rows,
                     const std::vector<double>& lambda,
                     FaceAssignment* assignment) {
  const double eps = kOnSurface * solid.bounding_box().Diagonal();
  const double force_zero = kForceZero * MaxEnergyGradient(path);
  int changes = 0;
  size_t r = 0;
  while (r < rows.size()) {
    const int i = rows[r].waypoint;
    const Vec3 p = path.row(i).transpose();
    WaypointFace& a = (*assignment)[i];
    // rows[r] is the waypoint's own face; guards (on_surface) follow it.
    const double own_force = lambda[r] * solid.face(a.face).Gradient(p).norm();
    size_t end = r + 1;
    while (end < rows.size() && rows[end].waypoint == i) ++end;
    if (feasibility == Feasibility::kOutside) {
      // F_m <= 0 holds the waypoint with force lambda |grad F| >= 0.
      if (a.held && own_force < -force_zero) {
        a.held = false;  // it wants to leave the surface outwards
        ++changes;
      } else if (own_force > force_zero && std::abs(SignedDistanceEstimate(
                                               solid.face(a.face), p)) <= eps) {
        const int k =
            SwitchTarget(solid, a.face, p, -EnergyGradient(path, i), eps);
        if (k >= 0) {
          a.face = k;
          a.held = false;
          ++changes;
        }
      }
    } else {
      // Read as inequalities F >= 0, the multipliers -lambda |grad F| must be
      // >= 0 at an edge; a held guard k with a negative own multiplier means
      // the path wants to continue on face k.
      int best = -1;
      double best_force = force_zero;
      for (size_t g = r + 1; g < end; ++g) {
        // Only a guard that is active (an edge) can hold the waypoint.
        if (SignedDistanceEstimate(solid.face(rows[g].face), p) > eps) continue;
        const double force =
            -lambda[g] * solid.face(rows[g].face).Gradient(p).norm();
        if (force > best_force) {
          best_force = force;
          best = rows[g].face;
        }
      }
      if (best >= 0 && -own_force < -force_zero) {
        a.face = best;
        ++changes;
      } else {
        for (int k = 0; k < solid.num_faces(); ++k) {
          if (SignedDistanceEstimate(solid.face(k), p) < -eps) {
            ++changes;  // off the solid: the next round guards face k
            break;
          }
        }
      }
    }
    r = end;
  }
  return changes;
}

int ImproveAcrossEdges(const Solid& solid, Feasibility feasibility, Path* path,
                       FaceAssignment* assignment) {
  const int n = static_cast<int>(path->rows());
  const double eps = kOnSurface * solid.bounding_box().Diagonal();
  FaceAssignment& faces = *assignment;
  int moves = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const bool edge_before = i > 1 && faces[i - 1].face != faces[i].face;
    const bool edge_after = i + 2 < n && faces[i + 1].face != faces[i].face;
    if (!edge_before && !edge_after) continue;
    const Vec3 p = path->row(i).transpose();
    const Vec3 mid = 0.5 * (path->row(i - 1) + path->row(i + 1)).transpose();
    Vec3 q = mid;
    int face = -1;
    bool on_face = false;
    bool projected = false;
    if (feasibility == Feasibility::kOutside && !solid.Inside(mid)) {
      double s = 0.0;
      face = MostOutsideFace(solid, mid, &s);
      on_face = s > -eps;
    } else {
      face = solid.NearestFace(mid);
      if (!solid.face(face).NearestSurfacePoint(mid, &q)) continue;
      on_face = true;
      projected = true;
    }
    if (face == faces[i].face) continue;
    // Strictly better by more than round-off (relative to the step).
    const double gain = (p - mid).squaredNorm() - (q - mid).squaredNorm();
    if (!(gain > 1e-12 * (p - mid).squaredNorm() + 1e-300)) continue;
    // A projected q must be a boundary point of the solid, not of the face's
    // extension. Checked last: BoundaryDistance is the costly test, and most
    // waypoints fail the two above.
    if (projected && solid.BoundaryDistance(q) > eps) continue;
    path->row(i) = q.transpose();
    faces[i].face = face;
    faces[i].held =
        feasibility == Feasibility::kOutside && on_face &&
        EnergyGradient(*path, i).dot(solid.face(face).Gradient(q)) < 0;
    ++moves;
  }
  return moves;
}

Path RefinePath(const Solid& solid, Feasibility feasibility,
                const Eigen::Ref<const Path>& coarse,
                const FaceAssignment& coarse_faces, int n_fine,
                FaceAssignment* fine_faces) {
  const int n_coarse = static_cast<int>(coarse.rows());
  Path fine = search::ResampleByIndex(coarse, n_fine);
  FaceAssignment faces(n_fine);
  const bool on_surface = feasibility == Feasibility::kOnSurface;
  for (int j = 1; j + 1 < n_fine; ++j) {
    const double t = static_cast<double>(j) * (n_coarse - 1) / (n_fine - 1);
    const int seg = std::min(static_cast<int>(t), n_coarse - 2);
    Vec3 p = fine.row(j).transpose();
    // The fixed ends carry no face: they defer to their neighbour.
    const bool has_a = seg >= 1;
    const bool has_b = seg + 1 <= n_coarse - 2;
    const WaypointFace& a = coarse_faces[has_a ? seg : seg + 1];
    const WaypointFace& b = coarse_faces[has_b ? seg + 1 : seg];
    WaypointFace& out = faces[j];
    if (a.face == b.face) {
      out.face = a.face;
      out.held = a.held && b.held;
      const Face& face = solid.face(out.face);
      if (on_surface || out.held || face.Value(p) > 0.0) {
        p = ProjectAlongGradient(face, p);
      }
    } else if (on_surface || solid.Inside(p)) {
      // A segment across an edge: start on the nearest face.
      out.face = solid.NearestFace(p);
      out.held = !on_surface;
      Vec3 q;
      if (solid.face(out.face).NearestSurfacePoint(p, &q)) p = q;
    } else {
      double s = 0.0;
      out.face = MostOutsideFace(solid, p, &s);
      out.held = false;
    }
    fine.row(j) = p.transpose();
  }
  *fine_faces = std::move(faces);
  return fine;
}

double PolishPath(const Solid& solid, Feasibility feasibility,
                  const FaceAssignment& assignment, Path* path) {
  double max_move = 0.0;
  for (int i = 1; i + 1 < path->rows(); ++i) {
    const Vec3 p = path->row(i).transpose();
    if (feasibility == Feasibility::kOutside && !solid.Inside(p)) continue;
    const Face& face = solid.face(assignment[i].face);
    Vec3 q = ProjectAlongGradient(face, p);
    if (feasibility == Feasibility::kOutside) {
      // Rounding may leave F = +1e-17: step out by a few ulps of |q|.
      for (int k = 0; k < 4 && solid.Inside(q); ++k) {
        const Vec3 g = face.Gradient(q);
        q -= (4e-16 * (1.0 + q.norm()) / g.norm()) * g;
      }
    }
    max_move = std::max(max_move, (q - p).norm());
    path->row(i) = q.transpose();
  }
  return max_move;
}

}  // namespace bladepath::ipopt
