#include "solvers/search/proof_search.h"

#include <algorithm>
#include <utility>

#include "problems/certify/branch_bound.h"

namespace bladepath::search {

ProofSearchResult RunProofSearch(const Problem& problem, LocalSolver& solver,
                                 const Budget& budget, double gap,
                                 LocalResult* best) {
  ProofSearchResult out;
  if (budget.Exhausted()) return out;
  out.run = true;
  certify::BranchBoundOptions bb;
  bb.tol = gap;
  bb.polish = false;  // the search polishes with its local solver
  bb.max_nodes = kProofMaxNodes;
  bb.max_newton_steps = kProofMaxNewtonSteps;
  bb.max_time_s = budget.RemainingTime();
  bb.incumbent = solver.OnBoundary(*best);
  const certify::BranchBoundResult proof = certify::BranchAndBound(problem, bb);
  out.status = certify::CertifyStatusName(proof.status);
  out.reason = proof.reason;
  out.lower_bound = proof.lower_bound;
  out.nodes = proof.nodes;
  // The proof found a lower basin: the local solver settles it.
  if (proof.best_path.rows() == problem.num_waypoints &&
      proof.upper_bound < best->energy && !budget.Exhausted()) {
    LocalResult polished = solver.Resolve(proof.best_path);
    if (polished.settled && polished.energy < best->energy) {
      *best = std::move(polished);
      out.won = true;
    }
  }
  // Certified against the incumbent the phase keeps, not against the
  // proof's own path (which the local solver may not have settled).
  out.certified = proof.status == certify::CertifyStatus::kCertified &&
                  best->energy - proof.lower_bound <= gap * best->energy;
  return out;
}

nlohmann::json ProofSearchDetails(const ProofSearchResult& r) {
  nlohmann::json j = {{"run", r.run},
                      {"status", r.status},
                      {"nodes", r.nodes},
                      {"won", r.won},
                      {"certified", r.certified}};
  j["lower_bound"] =
      r.run ? nlohmann::json(r.lower_bound) : nlohmann::json(nullptr);
  if (!r.reason.empty()) j["reason"] = r.reason;
  return j;
}

}  // namespace bladepath::search
