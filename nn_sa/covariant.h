#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nn_sa/integrator.h"

namespace bladepath::nn_sa {

// W = I + c L over the n interior waypoints, L = tridiag(-1, 2, -1) the
// path Laplacian (the Hessian of E_l is 2 L). W is constant, so CHOLMOD
// factors it once; each Solve is two O(n) triangular sweeps.
class PathLaplacianSolver {
 public:
  PathLaplacianSolver(int n, double c);
  ~PathLaplacianSolver();
  PathLaplacianSolver(const PathLaplacianSolver&) = delete;
  PathLaplacianSolver& operator=(const PathLaplacianSolver&) = delete;

  int size() const { return n_; }
  // Replaces the n x 3 block `b` (interior rows) by W^{-1} b.
  void Solve(Eigen::Ref<Path> b);

 private:
  struct Cholmod;
  int n_;
  std::unique_ptr<Cholmod> cholmod_;
};

// Solves (tridiag(-b I, (1 + 2b) I + tau K_i, -b I)) u = v in place over
// the rows of v (m rows, 3 columns) by a block LDL^T sweep, O(m).
// (*blocks)[i + 1] holds row i's K_i (SPD or PSD) on entry and is
// overwritten by the pivot inverses; (*blocks)[0] is not used. b >= 0.
void SolveBlockTridiagonal(double b, double tau, std::vector<Mat3>* blocks,
                           Eigen::Ref<Path> v);

// The covariant flow (CHOMP's covariant gradient, Zucker et al. 2013): per
// loop, with W = I + a L constant and factored once,
//   P <- P + tau W^{-1} v(P),   a = kappa (N - 1)^2 / pi^2,
//   tau = step sqrt(1 + 4 a).
// W is symmetric positive definite, so W^{-1} v is a descent direction of E
// wherever v = -eta_1 dE/dP (eq. 11), and v = 0 stays the fixed point: the
// equilibria are the faithful flow's. Why these a and tau: the diagonal of
// W^{-1} is about 1 / sqrt(1 + 4 a), so a waypoint's own response to its
// (stiff, local) penalty push is the faithful flow's `step`; a lambda_min = 1
// (lambda_min ~ pi^2 / (N - 1)^2 the slowest eigenvalue of L) makes the
// slowest length mode contract ~ (N - 1) / pi times faster than under the
// faithful flow, whose rate is 2 eta_1 step lambda_min per loop. Loops then
// grow like N, not N^2. Rows 0 and N-1 stay fixed; v must be zero there.
//
// Linearly implicit penalty (set_stiffness): the explicit step above is
// stable only while tau / (1 + kappa) times the penalty's stiffness stays
// small, and tau grows like N (at N = 10^4 one Step-two loop threw the path
// 11.5 m out). With K the per-waypoint PSD part of eta_1 d2C/dP2, the loop
//   P <- P + tau u,   (W + tau K) u = v(P),
// treats the penalty implicitly (linearised backward Euler): a stiff normal
// mode moves by about a Newton step on C, not by tau times its gradient. K
// changes every loop, so W + tau K (block tridiagonal, 3 x 3 blocks) is
// factored every loop by a block LDL^T sweep, O(N). Where K = 0 it is the
// explicit step; u = 0 iff v = 0, so the equilibria are unchanged.
class CovariantIntegrator final : public Integrator {
 public:
  // Fills (*blocks)[i], i = 0..N-1, with waypoint i's stiffness K_i.
  using PathStiffness = std::function<void(const Eigen::Ref<const Path>&,
                                           std::vector<Mat3>* blocks)>;
  CovariantIntegrator(double step, double kappa) : step_(step), kappa_(kappa) {}
  // The linearisation of C holds over about one sigmoid width, so a loop
  // may move no waypoint farther than `metres`: the step is scaled down as a
  // whole (the same direction, so still a descent direction). <= 0: none.
  void set_max_move(double metres) { max_move_ = metres; }
  // Unset (this class's default): the explicit step, W factored once by
  // CHOLMOD. Set: the linearly implicit step above. length_rate = 2 eta_1 also
  // treats the length term -eta_1 2 L implicitly (then the matrix is W + tau (2
  // eta_1 L + K)); 0 leaves it explicit.
  void set_stiffness(PathStiffness stiffness, double length_rate = 0.0) {
    stiffness_ = std::move(stiffness);
    length_rate_ = length_rate;
  }
  std::string name() const override { return "covariant"; }
  // `duration` is ignored: the loop's step is the constructor's, because a
  // and tau are tied to it.
  bool Advance(const PathRhs& f, double duration, Path* x) override;
  double smoothing() const { return a_; }  // a, once sized
  double tau() const { return tau_; }

 private:
  double step_;
  double kappa_;
  double a_ = 0.0;
  double tau_ = 0.0;
  double max_move_ = 0.0;
  double length_rate_ = 0.0;
  Eigen::Index sized_ = 0;  // N that a_, tau_ and solver_ are sized for
  std::unique_ptr<PathLaplacianSolver> solver_;  // sized on the first call
  PathStiffness stiffness_;
  std::vector<Mat3> blocks_;  // K_i, then the inverse pivots D_i^{-1}
  Path v_;
};

}  // namespace bladepath::nn_sa
