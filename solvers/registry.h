#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "problems/solver.h"

namespace bladepath {

// Every solver bladepath knows, sorted by name.
std::vector<std::string> SolverNames();
// Throws InputError("solver", ...) for an unknown name.
std::unique_ptr<Solver> MakeSolver(const std::string& name);

// Merges the problem file's options with --set KEY=VALUE pairs (these win),
// validates every key (common keys, and <solver>.<key> for every solver, not
// only the selected one) and types the selected solver's options.
SolveRequest BuildRequest(const Problem& problem, const Solver& solver,
                          const std::map<std::string, std::string>& set);

// "KEY=VALUE" pairs of --set; throws InputError("--set", ...) if malformed.
std::map<std::string, std::string> ParseSetPairs(
    const std::vector<std::string>& pairs);

// A backend that needs no state of its own: its name, its option specs and
// its solve (Solver::Solve's DoSolve). Ipopt, which also types Ipopt's own
// options, is a class of its own.
using OptionSpecsFn = std::vector<OptionSpec> (*)();
using SolveFn = SolveResult (*)(const Problem&, const SolveRequest&);
std::unique_ptr<Solver> MakeFunctionSolver(std::string name,
                                           OptionSpecsFn option_specs,
                                           SolveFn solve,
                                           Capabilities capabilities = {});

// Factories, one per backend; each lives beside its backend (nn_sa's in
// nn_sa/nn_sa_solver.h).
std::unique_ptr<Solver> MakeStraightSolver();
std::unique_ptr<Solver> MakeIpoptSolver();
std::unique_ptr<Solver> MakeCeresSolver();
std::unique_ptr<Solver> MakeCeresEnergySolver();
std::unique_ptr<Solver> MakeTinySolver();

}  // namespace bladepath
