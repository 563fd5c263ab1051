#include "solvers/constraints/face.h"

#include <stdexcept>
#include <utility>

namespace bladepath::constraints {

namespace {

// Rows per free waypoint of an assignment's rows.
int RowsPerWaypoint(const Solid& solid, Feasibility feasibility) {
  return feasibility == Feasibility::kOnSurface ? solid.num_faces() : 1;
}

// The rows FaceSet(solid, feasibility, faces) holds, written from `row` on
// (room for AssignedCount of them).
void WriteAssignedRows(const Solid& solid, Feasibility feasibility,
                       const search::FaceAssignment& faces, FaceRow* row) {
  const int per_waypoint = RowsPerWaypoint(solid, feasibility);
  for (size_t i = 1; i + 1 < faces.size(); ++i) {
    const int w = static_cast<int>(i);
    const int assigned = faces[i].face;
    if (assigned < 0 || assigned >= solid.num_faces()) {
      throw std::invalid_argument("FaceSet: bad assigned face");
    }
    if (feasibility == Feasibility::kOutside) {
      *row++ = {w, assigned,
                faces[i].held ? FaceRow::Kind::kEqual : FaceRow::Kind::kAtMost};
      continue;
    }
    for (int m = 0; m < per_waypoint; ++m) {
      *row++ = {
          w, m,
          m == assigned ? FaceRow::Kind::kEqual : FaceRow::Kind::kAtLeast};
    }
  }
}

size_t AssignedCount(const Solid& solid, Feasibility feasibility,
                     const search::FaceAssignment& faces) {
  return faces.size() < 2
             ? 0
             : (faces.size() - 2) *
                   static_cast<size_t>(RowsPerWaypoint(solid, feasibility));
}

std::vector<FaceRow> AssignedRows(const Solid& solid, Feasibility feasibility,
                                  const search::FaceAssignment& faces) {
  std::vector<FaceRow> rows(AssignedCount(solid, feasibility, faces));
  WriteAssignedRows(solid, feasibility, faces, rows.data());
  return rows;
}

}  // namespace

FaceSet::FaceSet(const Solid& solid, Feasibility feasibility,
                 std::vector<FaceRow> rows)
    : solid_(&solid), feasibility_(feasibility), rows_(std::move(rows)) {
  for (const FaceRow& row : rows_) {
    if (row.waypoint < 1 || row.face < 0 || row.face >= solid.num_faces()) {
      throw std::invalid_argument("FaceSet: bad face row");
    }
  }
}

FaceSet::FaceSet(const Solid& solid, Feasibility feasibility,
                 const search::FaceAssignment& faces)
    : FaceSet(solid, feasibility, AssignedRows(solid, feasibility, faces)) {}

void FaceSet::Assign(const search::FaceAssignment& faces) {
  if (AssignedCount(*solid_, feasibility_, faces) != rows_.size()) {
    throw std::invalid_argument("FaceSet::Assign: another number of rows");
  }
  WriteAssignedRows(*solid_, feasibility_, faces, rows_.data());
}

std::string FaceSet::metric() const {
  return feasibility_ == Feasibility::kOnSurface ? "max_surface_gap"
                                                 : "max_penetration";
}

double FaceSet::lower(int row) const {
  return rows_[row].kind == FaceRow::Kind::kAtMost ? -kInfinity : 0.0;
}

double FaceSet::upper(int row) const {
  return rows_[row].kind == FaceRow::Kind::kAtLeast ? kInfinity : 0.0;
}

RowEval FaceSet::Evaluate(int row, const Vec3* points, bool derivatives) const {
  const Face& face = solid_->face(rows_[row].face);
  RowEval e;
  e.value = face.Value(points[0]);
  if (!derivatives) return e;
  e.gradient.head<3>() = face.Gradient(points[0]);
  e.hessian.topLeftCorner<3, 3>() = face.Hessian(points[0]);
  return e;
}

}  // namespace bladepath::constraints
