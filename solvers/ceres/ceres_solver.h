#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problems/solver.h"

namespace bladepath {

// The path problem as nonlinear least squares for Ceres (docs/ceres.md):
// segment residuals give E_l; feasibility is a hinge penalty on an assigned
// face per waypoint, continued in weight, then an exact projection.
class CeresSolver final : public Solver {
 public:
  std::string name() const override { return "ceres"; }
  std::vector<OptionSpec> option_specs() const override;

 private:
  SolveResult DoSolve(const Problem& problem,
                      const SolveRequest& request) const override;
};

// The seed's E = E_l + E_c (its penalty network at fixed temperatures)
// minimised by Ceres from the straight line: a different algorithm, so a
// solver of its own (docs/ceres.md).
class CeresEnergySolver final : public Solver {
 public:
  std::string name() const override { return "ceres_energy"; }
  std::vector<OptionSpec> option_specs() const override;

 private:
  SolveResult DoSolve(const Problem& problem,
                      const SolveRequest& request) const override;
};

}  // namespace bladepath
