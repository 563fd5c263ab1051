#pragma once

#include <memory>

#include "problems/solver.h"

namespace bladepath::search {

// search.strategy=global: the proof is the search. The backend's local
// solver alone (search.strategy=none) gives the first incumbent; the branch
// and bound over face assignments (problems/certify/branch_bound.h) then
// proves a global lower bound and finds better paths, and the local solver
// polishes the best of them. The result carries the proven bound.
// search.strategy=auto is global where GlobalByDefault says so. Any other
// strategy passes through to the backend unchanged.
std::unique_ptr<Solver> WithGlobalStrategy(std::unique_ptr<Solver> backend);

// Where the proof is the faster search at equal energy: cambered segments
// (the paper's middle part) without a robot block. On the cross-check's 320
// random segments and the bench sections it gives the same energies as the
// first stage and searches in less time; on cones it can stop at a higher
// energy and on cylinders it costs more (docs/certify/strategies.md).
bool GlobalByDefault(const Problem& problem);

}  // namespace bladepath::search
