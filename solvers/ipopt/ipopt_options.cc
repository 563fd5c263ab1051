#include <dlfcn.h>
#include <dmumps_c.h>  // MUMPS_VERSION

#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "solvers/ipopt/ipopt_local.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "solvers/search/moves.h"

// Ipopt 3.11 times every task (each evaluation, factorisation and solve)
// with CpuTime and SysTime, two getrusage system calls each, a large share
// of a small solve (docs/ipopt.md). Nothing here reads those statistics, so
// these definitions interpose libipopt's (called through its PLT): CpuTime is
// the monotonic clock (vDSO, no system call), which also makes Ipopt's
// max_cpu_time the wall-clock limit that max_time_s documents, and SysTime
// is 0. IpoptSpeed.TimingHooksInterposeIpopts checks they are the ones
// libipopt calls.
namespace Ipopt {
Number CpuTime() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
Number SysTime() { return 0.0; }
}  // namespace Ipopt

// MUMPS 5.5 ends every call (each factorisation and each solve) by sizing
// what a save to disk (JOB=7) would write: DMUMPS_COMPUTE_MEMORY_SAVE walks
// the ~200 fields of its structure by name, with gfortran string compares,
// a large share of a small solve (docs/ipopt.md). The sizes only fill
// RINFO(7:8), RINFOG(17:18) and KEEP8(55:58) for the save/restore feature,
// which Ipopt never uses, so this definition interposes libdmumps's (called
// through its PLT) and reports 0. Built against another MUMPS it forwards to
// the real one.
extern "C" void __dmumps_save_restore_MOD_dmumps_compute_memory_save(
    void* id, std::int64_t* total_file_size, std::int64_t* total_struc_size) {
  constexpr bool kMumps55 = MUMPS_VERSION[0] == '5' &&
                            MUMPS_VERSION[1] == '.' &&
                            MUMPS_VERSION[2] == '5' && MUMPS_VERSION[3] == '.';
  if (!kMumps55) {
    using Real = void (*)(void*, std::int64_t*, std::int64_t*);
    static const Real real = reinterpret_cast<Real>(dlsym(
        RTLD_NEXT, "__dmumps_save_restore_MOD_dmumps_compute_memory_save"));
    if (real != nullptr) {
      real(id, total_file_size, total_struc_size);
      return;
    }
  }
  *total_file_size = 0;
  *total_struc_size = 0;
}

namespace bladepath {
namespace ipopt {
namespace {

struct CodeInfo {
  Ipopt::ApplicationReturnStatus code;
  const char* name;
  SolveStatus status;
};

// Every return code of Ipopt 3.11 and its status, from return_codes.def.
const CodeInfo kCodes[] = {
#define BLADEPATH_IPOPT_CODE(code, status) \
  {Ipopt::code, #code, SolveStatus::status},
#include "solvers/ipopt/return_codes.def"
#undef BLADEPATH_IPOPT_CODE
};

const CodeInfo* FindCode(int code) {
  for (const CodeInfo& info : kCodes) {
    if (static_cast<int>(info.code) == code) return &info;
  }
  return nullptr;
}

}  // namespace

// Ipopt's registered options, built once per thread (the IpoptApplication
// constructor that registers them all is a noticeable cost per solve,
// docs/ipopt.md): per thread, since SmartPtr reference counts are not atomic.
// They serve option typing and every solve's application.
Ipopt::SmartPtr<Ipopt::RegisteredOptions> Registry() {
  thread_local const Ipopt::SmartPtr<Ipopt::RegisteredOptions> registry = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
        new Ipopt::IpoptApplication(false, false);
    return app->RegOptions();
  }();
  return registry;
}

// bladepath's own keys (option_specs); everything else under ipopt.* goes
// to Ipopt.
bool IsOwnKey(const std::string& key) {
  static const std::set<std::string> keys = [] {
    std::set<std::string> k;
    for (const OptionSpec& spec : IpoptSolver().option_specs()) {
      k.insert(spec.key);
    }
    return k;
  }();
  return keys.count(key) > 0;
}

// Ipopt settings bladepath changes from Ipopt's defaults (all overridable).
nlohmann::json DefaultIpoptOptions() {
  return {
      {"print_level", 0},          // nothing on stdout, which carries JSON
      {"sb", "yes"},               // no banner
      {"linear_solver", "mumps"},  // the one Debian ships
      // Inequalities are not relaxed: feasibility is judged on exact depth.
      {"bound_relax_factor", 0.0},
      // Constraint values F (about m^2) to near round-off, whatever tol is.
      {"constr_viol_tol", 1e-12},
      // lambda * slack of an inequality is energy given away: keep it tiny.
      {"compl_inf_tol", 1e-12},
      // Speed (docs/ipopt.md): no least-squares multiplier start (the first
      // Newton step finds them), AMD ordering (METIS runs are not
      // bit-reproducible here), and a MUMPS workspace sized for these
      // banded systems instead of 10x the estimate.
      {"constr_mult_init_max", 0.0},
      {"mumps_pivot_order", 0},
      {"mumps_mem_percent", 10},
      // No MUMPS scaling: its automatic choice recomputes a scaling at every
      // factorisation, more work than these small, well-scaled systems need
      // (Ipopt's residual check still triggers refinement).
      {"mumps_scaling", 0},
      // Adaptive mu: fewer iterations when inequalities bind. LOQO's rule
      // takes as few iterations here as Mehrotra's probing, without its extra
      // (predictor) solve per iteration.
      {"mu_strategy", "adaptive"},
      {"mu_oracle", "loqo"},
      // No forced refinement solve per step: one MUMPS call less each time;
      // Ipopt still refines whenever the residual ratio exceeds its bound.
      {"min_refinement_steps", 0},
      // Inequality bound multipliers start near 0 instead of 1: most rows of
      // a start are inactive or held by pins (equalities), and z = 1 sets a
      // large initial complementarity that mu must work off in every
      // re-solve of the searches. The Newton steps find the multipliers, as
      // with constr_mult_init_max = 0.
      {"bound_mult_init_val", 1e-8},
  };
}

// Ipopt's tol is absolute. Below about sqrt(eps E) the energy cannot resolve
// a Newton step's decrease and the line search stalls, so the default is
// lifted to a multiple of that floor, with E_ref = |goal - start|^2 / (N - 1)
// (the straight line's energy, a lower bound). A gradient error g costs
// about n^2 g^2 / (8 L^2) of relative energy: < 1e-10 at the floor.
double DefaultTol(const Problem& problem) {
  const double e_ref = (problem.goal - problem.start).squaredNorm() /
                       (problem.num_waypoints - 1);
  const double floor =
      4.0 * std::sqrt(std::numeric_limits<double>::epsilon() * e_ref);
  return std::max(kDefaultTol, 10.0 * floor);
}

namespace {

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
    return s.substr(1, s.size() - 2);
  }
  return s;
}

}  // namespace

nlohmann::json TypeIpoptOption(const std::string& key, const std::string& raw,
                               const std::string& field) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt =
      Registry()->GetOption(key);
  if (!Ipopt::IsValid(opt)) {
    throw InputError(field,
                     "unknown option; expected one of init, coarse_waypoints, "
                     "refine_ratio, max_rounds, polish, "
                     "a search.* option or an Ipopt 3.11 option");
  }
  const std::string value = Unquote(raw);
  switch (opt->Type()) {
    case Ipopt::OT_Integer: {
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || errno != 0 ||
          v < std::numeric_limits<int>::min() ||
          v > std::numeric_limits<int>::max() ||
          !opt->IsValidIntegerSetting(static_cast<Ipopt::Index>(v))) {
        std::ostringstream msg;
        msg << "invalid value '" << value << "'; expected an integer";
        if (opt->HasLower()) msg << " >= " << opt->LowerInteger();
        if (opt->HasUpper()) msg << " <= " << opt->UpperInteger();
        throw InputError(field, msg.str());
      }
      return static_cast<int>(v);
    }
    case Ipopt::OT_Number: {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(v) ||
          !opt->IsValidNumberSetting(v)) {
        std::ostringstream msg;
        msg << "invalid value '" << value << "'; expected a number";
        if (opt->HasLower()) {
          msg << (opt->LowerStrict() ? " > " : " >= ") << opt->LowerNumber();
        }
        if (opt->HasUpper()) {
          msg << (opt->UpperStrict() ? " < " : " <= ") << opt->UpperNumber();
        }
        throw InputError(field, msg.str());
      }
      return v;
    }
    case Ipopt::OT_String: {
      if (!opt->IsValidStringSetting(value)) {
        std::string valid;
        for (const auto& entry : opt->GetValidStrings()) {
          valid += (valid.empty() ? "" : ", ") + entry.value_;
        }
        throw InputError(
            field, "unknown value '" + value + "'; expected one of " + valid);
      }
      return opt->MapStringSetting(value);
    }
    default:
      throw InputError(field, "option of unknown type");
  }
}

std::vector<int> AllReturnCodes() {
  std::vector<int> codes;
  for (const CodeInfo& info : kCodes) codes.push_back(info.code);
  return codes;
}

std::string ReturnCodeName(int code) {
  if (code == kNotRun) return "not_run";
  const CodeInfo* info = FindCode(code);
  return info ? info->name : "unknown(" + std::to_string(code) + ")";
}

bool IsIpoptOption(const std::string& key) {
  return Ipopt::IsValid(Registry()->GetOption(key));
}

SolveStatus StatusFromReturnCode(int code) {
  const CodeInfo* info = FindCode(code);
  return info ? info->status : SolveStatus::kNumericalError;
}

}  // namespace ipopt

std::vector<OptionSpec> IpoptSolver::option_specs() const {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = {
      {"init",
       T::kString,
       "surface",
       {"surface", "straight"},
       "surface: the straight line projected onto the boundary, solved "
       "coarse-to-fine; straight: the plain straight line (eq. 15) at N"},
      {"coarse_waypoints",
       T::kInt,
       16,
       {},
       "first level of coarse-to-fine (N > 2x this); 0 disables it"},
      {"refine_ratio", T::kInt, 8, {}, "waypoint ratio between levels (>= 2)"},
      {"max_rounds",
       T::kInt,
       20,
       {},
       "face re-assignment rounds per level (>= 1)"},
      {"polish",
       T::kBool,
       true,
       {},
       "project waypoints onto their faces after the last solve"},
  };
  for (OptionSpec& spec : search::SharedSearchOptionSpecs()) {
    specs.push_back(std::move(spec));
  }
  return specs;
}

nlohmann::json IpoptSolver::ResolveOptions(
    const std::map<std::string, std::string>& raw) const {
  std::map<std::string, std::string> own;
  std::map<std::string, std::string> passed;
  for (const auto& [full_key, value] : raw) {
    const std::string key =
        full_key.rfind("ipopt.", 0) == 0 ? full_key.substr(6) : full_key;
    (ipopt::IsOwnKey(key) ? own : passed)[key] = value;
  }
  nlohmann::json resolved = Solver::ResolveOptions(own);
  const int coarse = resolved["coarse_waypoints"].get<int>();
  if (coarse < 0 || coarse == 1 || coarse == 2) {
    throw InputError("ipopt.coarse_waypoints", "must be 0 (off) or at least 3");
  }
  if (resolved["refine_ratio"].get<int>() < 2) {
    throw InputError("ipopt.refine_ratio", "must be >= 2");
  }
  if (resolved["max_rounds"].get<int>() < 1) {
    throw InputError("ipopt.max_rounds", "must be >= 1");
  }
  resolved.update(ipopt::DefaultIpoptOptions());
  for (const auto& [key, value] : passed) {
    resolved[key] = ipopt::TypeIpoptOption(key, value, "ipopt." + key);
  }
  return resolved;
}

}  // namespace bladepath
