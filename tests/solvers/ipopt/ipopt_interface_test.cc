// The Ipopt backend's interface: the status mapping, the option
// pass-through and its errors, the command line's stdout, the details
// contract, and the interposed timing hooks.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <coin/IpUtils.hpp>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

constexpr double kPi = 3.14159265358979323846;

Problem LoadPart(const std::string& name) {
  return LoadProblem(testing::SourcePath("problems/" + name + ".json"));
}

SolveResult SolveIpopt(const Problem& problem,
                       const std::map<std::string, std::string>& set = {}) {
  return testing::SolveWith("ipopt", problem, set);
}

Problem Cylinder(double dtheta, int n) {
  return ParseProblem(testing::CylinderProblemJson(0.95, dtheta, 2.0, n));
}

// --------------------------------------------------------------- statuses

TEST(IpoptStatus, EveryReturnCodeIsMapped) {
  // Ipopt 3.11's ApplicationReturnStatus values (IpReturnCodes_inc.h).
  const std::map<int, SolveStatus> expected = {
      {0, SolveStatus::kConverged},        // Solve_Succeeded
      {1, SolveStatus::kAcceptable},       // Solved_To_Acceptable_Level
      {2, SolveStatus::kInfeasible},       // Infeasible_Problem_Detected
      {3, SolveStatus::kNumericalError},   // Search_Direction_Becomes_Too_Small
      {4, SolveStatus::kNumericalError},   // Diverging_Iterates
      {5, SolveStatus::kTimeLimit},        // User_Requested_Stop (our clock)
      {6, SolveStatus::kAcceptable},       // Feasible_Point_Found
      {-1, SolveStatus::kIterationLimit},  // Maximum_Iterations_Exceeded
      {-2, SolveStatus::kNumericalError},  // Restoration_Failed
      {-3, SolveStatus::kNumericalError},  // Error_In_Step_Computation
      {-4, SolveStatus::kTimeLimit},       // Maximum_CpuTime_Exceeded
      {-10, SolveStatus::kNumericalError},   // Not_Enough_Degrees_Of_Freedom
      {-11, SolveStatus::kNumericalError},   // Invalid_Problem_Definition
      {-12, SolveStatus::kNumericalError},   // Invalid_Option
      {-13, SolveStatus::kNumericalError},   // Invalid_Number_Detected
      {-100, SolveStatus::kNumericalError},  // Unrecoverable_Exception
      {-101, SolveStatus::kNumericalError},  // NonIpopt_Exception_Thrown
      {-102, SolveStatus::kNumericalError},  // Insufficient_Memory
      {-199, SolveStatus::kNumericalError},  // Internal_Error
  };
  const std::vector<int> codes = ipopt::AllReturnCodes();
  EXPECT_EQ(codes.size(), expected.size());
  std::set<std::string> names;
  for (int code : codes) {
    ASSERT_TRUE(expected.count(code)) << "unexpected code " << code;
    EXPECT_EQ(ipopt::StatusFromReturnCode(code), expected.at(code))
        << ipopt::ReturnCodeName(code);
    EXPECT_TRUE(names.insert(ipopt::ReturnCodeName(code)).second);
    EXPECT_EQ(ipopt::ReturnCodeName(code).find("unknown"), std::string::npos);
  }
  EXPECT_EQ(ipopt::StatusFromReturnCode(12345), SolveStatus::kNumericalError);
  EXPECT_EQ(ipopt::ReturnCodeName(12345), "unknown(12345)");
}

TEST(IpoptOptions, CommonToleranceAndIpoptTolReachIpopt) {
  const Problem p = LoadPart("root");
  EXPECT_EQ(SolveIpopt(p, {{"tolerance", "1e-7"}}).details.at("tol"), 1e-7);
  // The solver's own key wins over the common one.
  EXPECT_EQ(SolveIpopt(p, {{"tolerance", "1e-7"}, {"ipopt.tol", "1e-9"}})
                .details.at("tol"),
            1e-9);
  // A loose tolerance is visibly looser: on a long path it stops earlier,
  // further from the optimum.
  const Problem long_path = Cylinder(0.9 * kPi, 400);
  const SolveResult loose = SolveIpopt(long_path, {{"tolerance", "1e-1"}});
  const SolveResult tight = SolveIpopt(long_path);
  EXPECT_LT(loose.iterations, tight.iterations);
  EXPECT_GT(loose.metrics.energy, tight.metrics.energy * (1.0 + 1e-7));
}

TEST(IpoptStatus, LimitsComeBackAsLimitStatuses) {
  const Problem p = Cylinder(0.9 * kPi, 400);
  SolveResult r = SolveIpopt(p, {{"max_iterations", "1"}});
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(r.details.at("ipopt_status"), "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.waypoints.rows(), 400);  // still a full path
  r = SolveIpopt(p, {{"max_time_s", "1e-9"}});
  EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
  r = SolveIpopt(p, {{"ipopt.max_iter", "0"}});
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
}

// ---------------------------------------------------------------- options

TEST(IpoptOptions, AnyIpoptOptionPassesThroughTyped) {
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  const nlohmann::json o = solver->ResolveOptions({{"mu_strategy", "adaptive"},
                                                   {"max_iter", "77"},
                                                   {"acceptable_tol", "1e-5"},
                                                   {"init", "straight"}});
  EXPECT_EQ(o.at("mu_strategy"), "adaptive");
  EXPECT_TRUE(o.at("max_iter").is_number_integer());
  EXPECT_EQ(o.at("max_iter").get<int>(), 77);
  EXPECT_TRUE(o.at("acceptable_tol").is_number_float());
  EXPECT_EQ(o.at("init"), "straight");
  // Defaults: quiet, no banner, MUMPS.
  EXPECT_EQ(o.at("print_level").get<int>(), 0);
  EXPECT_EQ(o.at("sb"), "yes");
  EXPECT_EQ(o.at("linear_solver"), "mumps");
  // And they reach Ipopt: an adaptive-mu run still finds the optimum.
  const Problem p = Cylinder(0.7 * kPi, 30);
  const SolveResult r = SolveIpopt(p, {{"ipopt.mu_strategy", "adaptive"}});
  const double e_star = CylinderOptimalEnergy(0.95, 0.7 * kPi, 2.0, 30);
  EXPECT_LE(std::abs(r.metrics.energy - e_star), kOptimumGap * e_star);
  EXPECT_EQ(r.options.at("ipopt.mu_strategy"), "adaptive");
}

void ExpectInputError(const std::map<std::string, std::string>& raw,
                      const std::string& field) {
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  try {
    solver->ResolveOptions(raw);
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(IpoptOptions, BadOptionsNameTheKey) {
  ExpectInputError({{"no_such_option", "1"}}, "ipopt.no_such_option");
  ExpectInputError({{"max_iter", "many"}}, "ipopt.max_iter");
  ExpectInputError({{"max_iter", "1.5"}}, "ipopt.max_iter");
  ExpectInputError({{"tol", "-1"}}, "ipopt.tol");  // Ipopt: tol > 0
  ExpectInputError({{"tol", "abc"}}, "ipopt.tol");
  ExpectInputError({{"mu_strategy", "fastest"}}, "ipopt.mu_strategy");
  ExpectInputError({{"init", "random"}}, "ipopt.init");
  ExpectInputError({{"max_rounds", "0"}}, "ipopt.max_rounds");
  ExpectInputError({{"coarse_waypoints", "2"}}, "ipopt.coarse_waypoints");
  ExpectInputError({{"refine_ratio", "1"}}, "ipopt.refine_ratio");
}

// bladepath's own keys must not shadow an Ipopt option.
TEST(IpoptOptions, OwnKeysAreNotIpoptOptions) {
  EXPECT_TRUE(ipopt::IsIpoptOption("tol"));
  EXPECT_TRUE(ipopt::IsIpoptOption("mumps_pivot_order"));
  EXPECT_FALSE(ipopt::IsIpoptOption("no_such_option"));
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  for (const OptionSpec& spec : solver->option_specs()) {
    EXPECT_FALSE(ipopt::IsIpoptOption(spec.key)) << spec.key;
  }
}

std::string RunCli(const std::string& args, int* exit_code) {
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t got;
  while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0)
    out.append(buffer, got);
  const int status = pclose(pipe);
  *exit_code = WEXITSTATUS(status);
  return out;
}

TEST(IpoptCli, StdoutIsOnlyTheResultEvenWhenVerbose) {
  const std::string problem =
      std::string(BLADEPATH_SOURCE_DIR) + "/problems/root.json";
  for (const std::string extra : {"", " --set ipopt.print_level=5"}) {
    int code = -1;
    const std::string out =
        RunCli("solve " + problem + " --solver ipopt" + extra, &code);
    EXPECT_EQ(code, 0) << extra;
    const nlohmann::json j = nlohmann::json::parse(out);  // throws on banner
    EXPECT_EQ(j.at("solver"), "ipopt");
    EXPECT_EQ(j.at("status"), "converged");
  }
  int code = -1;
  RunCli("solve " + problem + " --solver ipopt --set ipopt.bogus=1", &code);
  EXPECT_EQ(code, 2);
}

TEST(IpoptWarmStart, CliInitFromStraightSolverResult) {
  const std::string problem =
      std::string(BLADEPATH_SOURCE_DIR) + "/problems/middle.json";
  const std::string init_file = ::testing::TempDir() + "/ipopt_init.json";
  int code = -1;
  RunCli("solve " + problem + " --solver straight --out " + init_file, &code);
  ASSERT_EQ(code, 3);  // the straight line is not a solution
  const std::string out =
      RunCli("solve " + problem + " --solver ipopt --init " + init_file, &code);
  EXPECT_EQ(code, 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("details").at("init"), "warm_start");
  const SolveResult cold = SolveIpopt(LoadPart("middle"));
  EXPECT_LE(std::abs(j.at("energy").get<double>() - cold.metrics.energy),
            1e-9 * cold.metrics.energy);
}

TEST(IpoptContract, DeterministicAndDetailed) {
  const Problem p = LoadPart("middle");
  const SolveResult a = SolveIpopt(p);
  const SolveResult b = SolveIpopt(p);
  EXPECT_TRUE((a.waypoints.array() == b.waypoints.array()).all());
  for (const char* key : {"iterations", "kkt_error", "time_ms",
                          "assignment_rounds", "ipopt_status", "levels"}) {
    EXPECT_TRUE(a.details.contains(key)) << key;
  }
  EXPECT_EQ(a.details.at("iterations").get<int>(), a.iterations);
  EXPECT_LE(a.details.at("kkt_error").get<double>(), 1e-6);
  EXPECT_GE(a.details.at("assignment_rounds").get<int>(), 1);
}

// ipopt_options.cc replaces libipopt's getrusage-based task clocks. libipopt
// calls them through its PLT, which binds to the first definition in the
// global lookup scope: that must be ours, not libipopt's.
TEST(IpoptSpeed, TimingHooksInterposeIpopts) {
  for (const char* name : {"_ZN5Ipopt7CpuTimeEv", "_ZN5Ipopt7SysTimeEv"}) {
    void* bound = dlsym(RTLD_DEFAULT, name);
    ASSERT_NE(bound, nullptr) << name;
    Dl_info info;
    ASSERT_NE(dladdr(bound, &info), 0) << name;
    EXPECT_EQ(std::string(info.dli_fname).find("libipopt"), std::string::npos)
        << name << " resolves into " << info.dli_fname;
  }
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv"),
            reinterpret_cast<void*>(&Ipopt::CpuTime));
  EXPECT_EQ(Ipopt::SysTime(), 0.0);
  const double t0 = Ipopt::CpuTime();
  EXPECT_GE(Ipopt::CpuTime(), t0);  // monotonic
}

// ... and MUMPS's per-call sizing of a save to disk (ipopt_options.cc).
TEST(IpoptSpeed, MumpsSaveSizingIsInterposed) {
  const char* name = "__dmumps_save_restore_MOD_dmumps_compute_memory_save";
  void* bound = dlsym(RTLD_DEFAULT, name);
  ASSERT_NE(bound, nullptr);
  Dl_info info;
  ASSERT_NE(dladdr(bound, &info), 0);
  EXPECT_EQ(std::string(info.dli_fname).find("dmumps"), std::string::npos)
      << name << " resolves into " << info.dli_fname;
  // The solves themselves are unchanged: see every other test here.
  const SolveResult r = SolveIpopt(LoadPart("middle"));
  EXPECT_EQ(r.status, SolveStatus::kConverged);
}

}  // namespace
}  // namespace bladepath
