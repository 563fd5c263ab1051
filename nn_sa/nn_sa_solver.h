#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "nn_sa/procedure.h"
#include "problems/solver.h"

namespace bladepath::nn_sa {

// Where alpha came from: the override or eq. 14.
struct AlphaChoice {
  double value = 0.0;
  std::string source;  // "override" or "eq14"
};

// Maps the typed nn_sa.* options and the common options onto the procedure;
// throws InputError naming the field for inconsistent values.
ProcedureOptions ProcedureOptionsFromRequest(const Problem& problem,
                                             const SolveRequest& request,
                                             AlphaChoice* alpha);

// The trace as CSV: K,step,T0,Tm,E,E_l,E_c,inside,start,x1,y1,z1,...
std::string TraceCsv(const std::vector<TraceRow>& trace);

}  // namespace bladepath::nn_sa

namespace bladepath {
// The `nn_sa` backend; solvers/registry.cc's table names it.
std::unique_ptr<Solver> MakeNnSaSolver();
}  // namespace bladepath
