#include "nn_sa/covariant.h"

#include <cholmod.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace bladepath::nn_sa {

struct PathLaplacianSolver::Cholmod {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  cholmod_dense* b = nullptr;
  // cholmod_solve2's reusable outputs and workspaces: no allocation per step.
  cholmod_dense* x = nullptr;
  cholmod_dense* y = nullptr;
  cholmod_dense* e = nullptr;
};

PathLaplacianSolver::PathLaplacianSolver(int n, double c)
    : n_(n), cholmod_(std::make_unique<Cholmod>()) {
  if (n < 1) throw std::invalid_argument("PathLaplacianSolver: n < 1");
  cholmod_common* cc = &cholmod_->common;
  cholmod_start(cc);
  // A tridiagonal matrix needs no fill-reducing ordering, and simplicial
  // factorisation keeps BLAS threads (and their races) out.
  cc->nmethods = 1;
  cc->method[0].ordering = CHOLMOD_NATURAL;
  cc->postorder = false;
  cc->supernodal = CHOLMOD_SIMPLICIAL;
  cc->print = 0;
  // Lower triangle (stype < 0): diagonal 1 + 2c, sub-diagonal -c.
  cholmod_triplet* t =
      cholmod_allocate_triplet(n, n, 2 * n - 1, -1, CHOLMOD_REAL, cc);
  int* ti = static_cast<int*>(t->i);
  int* tj = static_cast<int*>(t->j);
  double* tx = static_cast<double*>(t->x);
  size_t k = 0;
  for (int i = 0; i < n; ++i) {
    ti[k] = i, tj[k] = i, tx[k] = 1.0 + 2.0 * c, ++k;
    if (i + 1 < n) ti[k] = i + 1, tj[k] = i, tx[k] = -c, ++k;
  }
  t->nnz = k;
  cholmod_sparse* a = cholmod_triplet_to_sparse(t, k, cc);
  cholmod_free_triplet(&t, cc);
  cholmod_->factor = cholmod_analyze(a, cc);
  cholmod_factorize(a, cholmod_->factor, cc);
  cholmod_free_sparse(&a, cc);
  if (cc->status != CHOLMOD_OK || cholmod_->factor->minor != size_t(n)) {
    throw std::runtime_error(
        "PathLaplacianSolver: CHOLMOD factorisation failed");
  }
  cholmod_->b = cholmod_zeros(n, 3, CHOLMOD_REAL, cc);
}

PathLaplacianSolver::~PathLaplacianSolver() {
  cholmod_common* cc = &cholmod_->common;
  cholmod_free_dense(&cholmod_->b, cc);
  cholmod_free_dense(&cholmod_->x, cc);
  cholmod_free_dense(&cholmod_->y, cc);
  cholmod_free_dense(&cholmod_->e, cc);
  cholmod_free_factor(&cholmod_->factor, cc);
  cholmod_finish(cc);
}

void PathLaplacianSolver::Solve(Eigen::Ref<Path> b) {
  // CHOLMOD's dense matrices are column-major; a Path is row-major.
  double* bx = static_cast<double*>(cholmod_->b->x);
  for (int i = 0; i < n_; ++i) {
    for (int k = 0; k < 3; ++k) bx[i + k * n_] = b(i, k);
  }
  cholmod_common* cc = &cholmod_->common;
  if (!cholmod_solve2(CHOLMOD_A, cholmod_->factor, cholmod_->b, nullptr,
                      &cholmod_->x, nullptr, &cholmod_->y, &cholmod_->e, cc)) {
    throw std::runtime_error("PathLaplacianSolver: CHOLMOD solve failed");
  }
  const double* xx = static_cast<const double*>(cholmod_->x->x);
  for (int i = 0; i < n_; ++i) {
    for (int k = 0; k < 3; ++k) b(i, k) = xx[i + k * n_];
  }
}

bool CovariantIntegrator::Advance(const PathRhs& f, double /*duration*/,
                                  Path* x) {
  const Eigen::Index n = x->rows();
  if (n < 3) return true;
  if (sized_ != n) {
    sized_ = n;
    const double segments = static_cast<double>(n - 1);
    a_ = kappa_ * segments * segments / (M_PI * M_PI);
    tau_ = step_ * std::sqrt(1.0 + 4.0 * a_);
    // The implicit step refactors its own matrix every loop.
    if (!stiffness_) {
      solver_ =
          std::make_unique<PathLaplacianSolver>(static_cast<int>(n - 2), a_);
    }
  }
  if (v_.rows() != n) v_.resize(n, 3);
  f(*x, v_);
  ++evaluations_;
  if (stiffness_) {
    blocks_.resize(n);
    stiffness_(*x, &blocks_);
    // W + tau (length_rate L + K) = tridiag over b = a + tau length_rate.
    SolveBlockTridiagonal(a_ + tau_ * length_rate_, tau_, &blocks_,
                          v_.middleRows(1, n - 2));
  } else {
    solver_->Solve(v_.middleRows(1, n - 2));
  }
  double scale = tau_;
  if (max_move_ > 0.0) {
    const double largest =
        tau_ * v_.middleRows(1, n - 2).rowwise().norm().maxCoeff();
    if (largest > max_move_) scale *= max_move_ / largest;
  }
  x->middleRows(1, n - 2) += scale * v_.middleRows(1, n - 2);
  return true;
}

void SolveBlockTridiagonal(double b, double tau, std::vector<Mat3>* blocks,
                           Eigen::Ref<Path> v) {
  // Forward sweep: pivots D_i = A_i - b^2 D_{i-1}^{-1} (SPD, so invertible)
  // and y_i = v_i + b D_{i-1}^{-1} y_{i-1}; back sweep:
  // u_i = D_i^{-1} (y_i + b u_{i+1}).
  std::vector<Mat3>& k = *blocks;
  const Eigen::Index m = v.rows();
  const Mat3 diagonal = (1.0 + 2.0 * b) * Mat3::Identity();
  for (Eigen::Index i = 0; i < m; ++i) {
    Mat3 d = diagonal + tau * k[i + 1];
    if (i > 0) {
      d -= (b * b) * k[i];
      v.row(i) += (b * (k[i] * v.row(i - 1).transpose())).transpose();
    }
    k[i + 1] = d.inverse();
  }
  v.row(m - 1) = (k[m] * v.row(m - 1).transpose()).transpose();
  for (Eigen::Index i = m - 2; i >= 0; --i) {
    const Vec3 y = v.row(i).transpose() + b * v.row(i + 1).transpose();
    v.row(i) = (k[i + 1] * y).transpose();
  }
}

}  // namespace bladepath::nn_sa
