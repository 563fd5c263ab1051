#include "solvers/tiny/tiny_local.h"

#include <ceres/tiny_solver.h>

#include <algorithm>
#include <any>
#include <cmath>
#include <utility>
#include <vector>

#include "problems/metrics.h"
#include "solvers/search/resample.h"

namespace bladepath::tiny {
namespace {

using Tangent = Eigen::Matrix<double, 3, 2>;

// Newton on the height along the base normal: a handful of steps from the
// tangent plane; the graph is steep (no graph) below kMinSlope.
constexpr int kNewtonSteps = 30;
constexpr double kMinSlope = 1e-3;
// A residual that marks a trial point off the face's graph: its cost is
// far above any path's, so TinySolver rejects the step.
constexpr double kFailedResidual = 1e100;
// Tolerances of one run (x the part's size where they are lengths).
constexpr double kGradientTolerance = 1e-13;
constexpr double kParameterTolerance = 1e-14;
constexpr double kFunctionTolerance = 1e-12;  // x the start's cost
// A released waypoint deeper than this (x size) is held again; a held one
// is released where moving off its face lowers the energy (cosine between
// the energy's gradient and the face's above kReleaseCosine), and moves to
// another face it lies beyond by more than kBeyondOtherFace (x size).
constexpr double kHoldDepth = 1e-12;
constexpr double kReleaseCosine = 1e-7;
constexpr double kBeyondOtherFace = 1e-9;
// Boundary shifts: passes over the path, and the relative energy drop a
// shift must bring.
constexpr int kShiftPasses = 20;
constexpr double kShiftGain = 1e-10;
// A start's waypoint this close (x size) to the boundary starts held.
constexpr double kOnBoundary = 1e-9;
// A held waypoint's height over its tangent plane may exceed its tangent
// offset by this (x size): a base point from a face's own nearest-point
// search lies on it only to that search's tolerance.
constexpr double kReachSlack = 1e-6;

// On a quadric F(q + h n) = alpha h^2 + beta h + gamma: its root nearest
// h = 0 in the stable form, exactly; false if the line misses the surface.
bool QuadricHeight(const QuadricCoefficients& f, const Vec3& q, const Vec3& n,
                   double* h) {
  const Vec3 an = f.A * n;
  const double alpha = n.dot(an);
  const double beta = 2.0 * q.dot(an) + f.b.dot(n);
  const double gamma = q.dot(f.A * q) + f.b.dot(q) + f.c;
  const double disc = beta * beta - 4.0 * alpha * gamma;
  if (!(disc >= 0.0)) return false;
  const double denom = beta + std::copysign(std::sqrt(disc), beta);
  if (denom == 0.0) return false;
  *h = -2.0 * gamma / denom;
  return true;
}

// Any face: Newton on h from the tangent plane.
bool NewtonHeight(const Face& face, const Vec3& q, const Vec3& n, double reach,
                  double* h, bool* non_finite) {
  *h = 0.0;
  for (int k = 0; k < kNewtonSteps; ++k) {
    const Vec3 x = q + *h * n;
    const double v = face.Value(x);
    const Vec3 g = face.Gradient(x);
    if (!std::isfinite(v) || !g.allFinite()) {
      *non_finite = true;
      return false;
    }
    const double slope = g.dot(n);
    if (!(std::abs(slope) > kMinSlope * g.norm())) return false;
    const double step = v / slope;
    *h -= step;
    if (!(std::abs(*h) <= reach)) return false;
    if (std::abs(step) <= 1e-16 * (1.0 + std::abs(*h))) break;
  }
  return true;
}

// q moved along the unit normal n onto F = 0 (the face as a graph over the
// tangent plane through q's base point); false if F's gradient there turns
// away from n or the height outgrows the tangent offset `reach`.
bool OntoFace(const Face& face, const Vec3& q, const Vec3& n, double reach,
              Vec3* p, Vec3* grad, bool* non_finite) {
  double h = 0.0;
  const QuadricCoefficients* quadric = face.quadric();
  if (quadric != nullptr ? !QuadricHeight(*quadric, q, n, &h)
                         : !NewtonHeight(face, q, n, reach, &h, non_finite)) {
    return false;
  }
  if (!(std::abs(h) <= reach)) return false;
  *p = q + h * n;
  *grad = quadric != nullptr ? Vec3(2.0 * quadric->A * *p + quadric->b)
                             : face.Gradient(*p);
  if (!p->allFinite() || !grad->allFinite()) {
    *non_finite = true;
    return false;
  }
  return std::abs(grad->dot(n)) > kMinSlope * grad->norm();
}

Tangent TangentBasis(const Vec3& n) {
  int axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Vec3 t1 = n.cross(Vec3::Unit(axis)).normalized();
  Tangent t;
  t.col(0) = t1;
  t.col(1) = n.cross(t1);
  return t;
}

// The parameters of one free waypoint: a held one has two (its offset in
// the tangent plane at its base point), a released one its position.
struct Block {
  int waypoint = 0;
  int offset = 0;
  const Face* face = nullptr;  // null: released
  Vec3 base = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  Tangent tangent = Tangent::Zero();
};

// The energy sum |P_{i+1} - P_i|^2 as residuals r_i = P_{i+1} - P_i of the
// free waypoints' parameters, with the exact Jacobian: on a face, P(u) =
// base + T u + h(u) n with F(P) = 0, so dP/du = T - n (g^T T) / (g^T n).
class PathResiduals {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };

  PathResiduals(const Solid& solid, const search::FaceAssignment& faces,
                const Path& path, double size)
      : slack_(kReachSlack * size), path_(path) {
    const int n = static_cast<int>(path.rows());
    for (int i = 1; i + 1 < n; ++i) {
      Block b;
      b.waypoint = i;
      b.offset = num_parameters_;
      b.base = path.row(i).transpose();
      if (faces[i].held) {
        b.face = &solid.face(faces[i].face);
        b.normal = b.face->Gradient(b.base).normalized();
        b.tangent = TangentBasis(b.normal);
      }
      num_parameters_ += b.face != nullptr ? 2 : 3;
      blocks_.push_back(b);
    }
    derivatives_.resize(blocks_.size());
  }

  int NumResiduals() const { return 3 * (static_cast<int>(path_.rows()) - 1); }
  int NumParameters() const { return num_parameters_; }

  // Zero for held waypoints (their base points), positions for released.
  Eigen::VectorXd Start() const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(num_parameters_);
    for (const Block& b : blocks_) {
      if (b.face == nullptr) x.segment<3>(b.offset) = b.base;
    }
    return x;
  }

  // The waypoints at parameters x into path_; false if some held one has
  // left its face's graph.
  bool Positions(const double* x) const {
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const Block& b = blocks_[k];
      Eigen::Matrix3d& d = derivatives_[k];
      if (b.face == nullptr) {
        path_.row(b.waypoint) = Eigen::Map<const Vec3>(x + b.offset);
        d.setIdentity();
        continue;
      }
      const Eigen::Vector2d u(x[b.offset], x[b.offset + 1]);
      const Vec3 q = b.base + b.tangent * u;
      Vec3 p, g;
      if (!OntoFace(*b.face, q, b.normal, u.norm() + slack_, &p, &g,
                    &non_finite_)) {
        return false;
      }
      path_.row(b.waypoint) = p.transpose();
      const double slope = g.dot(b.normal);
      d.leftCols<2>() =
          b.tangent - b.normal * (g.transpose() * b.tangent) / slope;
    }
    return true;
  }

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const int nr = NumResiduals();
    Eigen::Map<Eigen::VectorXd> r(residuals, nr);
    if (!Positions(x)) {
      r.setConstant(kFailedResidual);
      return false;
    }
    for (int i = 0; i + 1 < path_.rows(); ++i) {
      r.segment<3>(3 * i) = (path_.row(i + 1) - path_.row(i)).transpose();
    }
    if (jacobian == nullptr) return true;
    Eigen::Map<Eigen::MatrixXd> j(jacobian, nr, num_parameters_);
    j.setZero();
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const Block& b = blocks_[k];
      const int cols = b.face != nullptr ? 2 : 3;
      const int i = b.waypoint;
      // Segment i - 1 ends at P_i, segment i starts there.
      j.block(3 * (i - 1), b.offset, 3, cols) = derivatives_[k].leftCols(cols);
      j.block(3 * i, b.offset, 3, cols) = -derivatives_[k].leftCols(cols);
    }
    return true;
  }

  const Path& path() const { return path_; }
  // Some face answered NaN or inf at a point this problem evaluated.
  bool non_finite() const { return non_finite_; }

 private:
  double slack_;
  mutable bool non_finite_ = false;
  mutable Path path_;  // ends fixed; free rows written by Positions
  std::vector<Block> blocks_;
  mutable std::vector<Eigen::Matrix3d> derivatives_;
  int num_parameters_ = 0;
};

// J^T J plus the LM diagonal is positive definite: Cholesky, unpivoted.
using LeastSquares =
    ceres::TinySolver<PathResiduals, Eigen::LLT<Eigen::MatrixXd>>;

// TinySolver's Status values, in their order.
constexpr const char* kTerminations[] = {
    "gradient_too_small", "relative_step_size_too_small", "cost_too_small",
    "hit_max_iterations", "cost_change_too_small"};
static_assert(LeastSquares::COST_CHANGE_TOO_SMALL == 4);

// TinySolver runs with the holds fixed until one meets its tolerances
// (each run restarts from the tangent planes at the waypoints reached).
// Returns whether one did.
bool RunToTolerance(const Problem& problem, const LocalSettings& s,
                    search::Budget* budget, LocalRun* run) {
  const double size = problem.Size();
  for (;;) {
    const int cap = std::min(s.run_iterations, budget->RunCap());
    if (budget->Exhausted() || cap <= 0) return false;
    const PathResiduals residuals(*problem.solid, run->faces, run->path, size);
    if (residuals.NumParameters() == 0) return true;
    Eigen::VectorXd x = residuals.Start();
    // TinySolver does not check its first evaluation.
    if (!residuals.Positions(x.data())) {
      run->non_finite = run->non_finite || residuals.non_finite();
      return false;
    }
    LeastSquares solver;
    solver.options.max_num_iterations = cap + 1;  // the first is the start
    solver.options.gradient_tolerance = kGradientTolerance * size;
    solver.options.parameter_tolerance = kParameterTolerance;
    solver.options.function_tolerance =
        kFunctionTolerance * 0.5 * PathEnergy(run->path);
    const auto& summary = solver.Solve(residuals, &x);
    const bool capped = summary.status == LeastSquares::HIT_MAX_ITERATIONS;
    budget->Add(capped ? std::max(0, summary.iterations - 1)
                       : summary.iterations);
    ++run->runs;
    run->termination = kTerminations[summary.status];
    if (residuals.non_finite()) {
      run->non_finite = true;
      return false;
    }
    // x is the last accepted point, on every face's graph.
    if (!residuals.Positions(x.data())) return false;
    run->path = residuals.path();
    if (!capped) return true;
  }
}

// A held waypoint on face `m`: its nearest point of that face's surface.
void Hold(const Solid& solid, int i, int m, LocalRun* run) {
  run->faces[i] = {m, true};
  Vec3 nearest;
  if (solid.face(m).NearestSurfacePoint(run->path.row(i).transpose(),
                                        &nearest)) {
    run->path.row(i) = nearest.transpose();
  }
}

// One active-set round's changes: released waypoints that ended inside are
// held on their nearest face; held ones move to another face they lie
// beyond, or are released where the energy pulls them off their face.
int UpdateHolds(const Problem& problem, LocalRun* run) {
  const Solid& solid = *problem.solid;
  const double size = problem.Size();
  int changes = 0;
  for (int i = 1; i + 1 < run->path.rows(); ++i) {
    const Vec3 p = run->path.row(i).transpose();
    search::WaypointFace& f = run->faces[i];
    if (!f.held) {
      if (solid.Penetration(p) > kHoldDepth * size) {
        Hold(solid, i, solid.NearestFace(p), run);
        ++changes;
      }
      continue;
    }
    const Vec3 g = 2.0 * (2.0 * p - run->path.row(i - 1).transpose() -
                          run->path.row(i + 1).transpose());
    const Vec3 grad = solid.face(f.face).Gradient(p);
    if (!grad.allFinite()) run->non_finite = true;
    // Beyond another face the waypoint has slid off its own face's part of
    // the boundary: it moves to the face it lies furthest beyond.
    int beyond = -1;
    double deepest = -kBeyondOtherFace * size;
    for (int m = 0; m < solid.num_faces(); ++m) {
      const double d = SignedDistanceEstimate(solid.face(m), p);
      if (!std::isfinite(d)) run->non_finite = true;
      if (m != f.face && d < deepest) {
        deepest = d;
        beyond = m;
      }
    }
    if (beyond >= 0) {
      Hold(solid, i, beyond, run);
      ++changes;
    } else if (g.dot(grad) > kReleaseCosine * g.norm() * grad.norm()) {
      f.held = false;
      ++changes;
    }
  }
  return changes;
}

// Active-set rounds from the run's holds until a round changes none.
void RunRounds(const Problem& problem, const LocalSettings& s,
               search::Budget* budget, LocalRun* run) {
  run->settled = false;
  for (int round = 0; round < s.max_rounds; ++round) {
    const bool met = RunToTolerance(problem, s, budget, run);
    ++run->rounds;
    if (!met) return;
    if (UpdateHolds(problem, run) == 0) {
      run->settled = true;
      return;
    }
  }
}

// Which of two consecutive held waypoints on different faces takes which
// face is a discrete choice the rounds never revisit: each boundary is
// moved by one waypoint either way, and a move kept (first improvement)
// if the settled result's energy is lower.
void ShiftBoundaries(const Problem& problem, const LocalSettings& s,
                     search::Budget* budget, LocalRun* run) {
  const int n = static_cast<int>(run->path.rows());
  double best = PathEnergy(run->path);
  for (int pass = 0; pass < kShiftPasses && run->settled; ++pass) {
    bool improved = false;
    for (int i = 1; i + 2 < n && !improved; ++i) {
      const search::WaypointFace a = run->faces[i], b = run->faces[i + 1];
      if (!a.held || !b.held || a.face == b.face) continue;
      for (int side = 0; side < 2 && !improved; ++side) {
        if (budget->Exhausted()) return;
        LocalRun trial = *run;
        if (side == 0) {
          Hold(*problem.solid, i, b.face, &trial);
        } else {
          Hold(*problem.solid, i + 1, a.face, &trial);
        }
        RunRounds(problem, s, budget, &trial);
        run->non_finite = run->non_finite || trial.non_finite;
        const double e = PathEnergy(trial.path);
        if (trial.settled && e < best * (1.0 - kShiftGain)) {
          ++trial.shifts;
          *run = std::move(trial);
          best = e;
          improved = true;
        }
      }
    }
    if (!improved) return;
  }
}

}  // namespace

LocalRun SolveLocal(const Problem& problem, const LocalSettings& s,
                    search::Budget* budget, const Path& start) {
  const Solid& solid = *problem.solid;
  const int n = static_cast<int>(start.rows());
  LocalRun run;
  run.path = start;
  run.path.row(0) = problem.start.transpose();
  run.path.row(n - 1) = problem.goal.transpose();
  run.faces.assign(n, {0, false});
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = run.path.row(i).transpose();
    if (solid.Inside(p) ||
        solid.BoundaryDistance(p) <= kOnBoundary * problem.Size()) {
      Hold(solid, i, solid.NearestFace(p), &run);
    }
  }
  RunRounds(problem, s, budget, &run);
  if (s.shift_boundaries) ShiftBoundaries(problem, s, budget, &run);
  // Whatever stopped the rounds, nothing is left inside.
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = run.path.row(i).transpose();
    if (solid.Inside(p)) run.path.row(i) = solid.ProjectOutside(p).transpose();
  }
  if (run.non_finite || !run.path.allFinite()) {
    run.settled = false;
    run.status = SolveStatus::kNumericalError;
  } else if (run.settled) {
    run.status = SolveStatus::kConverged;
  } else if (budget->TimeExhausted()) {
    run.status = SolveStatus::kTimeLimit;
  } else {
    // The iteration budget, or the rounds cap (tiny.max_rounds).
    run.status = SolveStatus::kIterationLimit;
  }
  return run;
}

search::LocalResult SearchLocal::Resolve(const Path& start) {
  LocalRun run = SolveLocal(problem_, s_, budget_, start);
  non_finite_ = non_finite_ || run.non_finite;
  search::LocalResult out;
  out.path = run.path;
  out.settled = run.settled;
  if (out.settled) out.energy = PathEnergy(run.path);
  out.state = std::move(run);
  return out;
}

search::LocalResult SearchLocal::SolveAt(const Path& start, bool* stop) {
  search::LocalResult r = Resolve(start);
  *stop = !IsSuccess(std::any_cast<const LocalRun&>(r.state).status);
  return r;
}

search::LocalResult SearchLocal::RefineTo(const search::LocalResult& coarse,
                                          int n, bool* stop) {
  return SolveAt(search::ResampleByIndex(coarse.path, n), stop);
}

double SearchLocal::Screen(Path* candidate) {
  const search::LocalResult r = Resolve(*candidate);
  *candidate = r.path;
  return Failed(r) ? search::Tightened{}.energy : Energy(r);
}

search::Tightened SearchLocal::Tighten(Path* candidate, const Path*) {
  return {Screen(candidate)};
}

double SearchLocal::Energy(const search::LocalResult& r) const {
  return PathEnergy(r.path);
}

bool SearchLocal::Failed(const search::LocalResult& r) const {
  return std::any_cast<const LocalRun&>(r.state).status ==
         SolveStatus::kNumericalError;
}

void SearchLocal::Finish(search::LocalResult chosen, SolveResult* result) {
  const LocalRun& best = std::any_cast<const LocalRun&>(chosen.state);
  nlohmann::json& details = result->details;
  int held = 0;
  for (int i = 1; i + 1 < best.path.rows(); ++i) {
    held += best.faces[i].held ? 1 : 0;
  }
  details["settled"] = best.settled;
  details["rounds"] = best.rounds;
  details["runs"] = best.runs;
  details["boundary_shifts"] = best.shifts;
  details["held_waypoints"] = held;
  details["termination"] = best.termination;
  details["non_finite_face"] = non_finite_;
  result->waypoints = best.path;
  // A face that answered NaN or inf anywhere in the solve: the search may
  // have settled round it, not at the optimum.
  result->status = non_finite_ ? SolveStatus::kNumericalError : best.status;
  result->iterations = budget_->used();
}

}  // namespace bladepath::tiny
