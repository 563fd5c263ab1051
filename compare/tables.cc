#include "compare/tables.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/result_io.h"
#include "solvers/versions.h"

namespace bladepath::compare {
namespace {

std::string G17(double x) {
  if (std::isnan(x)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string Short(double x) {
  if (std::isnan(x)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

double Num(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>()
                                               : std::nan("");
}

bool Succeeded(const RunRecord& r, double best) {
  const std::string status = r.result.value("status", "");
  if (status != "converged" && status != "acceptable") return false;
  const double pen = Num(r.result, "max_penetration");
  const double e = Num(r.result, "energy");
  return pen <= kFeasibilityTolerance &&
         (e - best) <= kSuccessGap * std::abs(best);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct ProblemGroup {
  std::string file;
  std::vector<const RunRecord*> runs;
};

std::map<std::string, ProblemGroup> ByProblem(
    const std::vector<RunRecord>& records) {
  std::map<std::string, ProblemGroup> groups;
  for (const RunRecord& r : records) {
    groups[r.run.problem].file = r.run.problem_file;
    groups[r.run.problem].runs.push_back(&r);
  }
  return groups;
}

double GroupBest(const ProblemGroup& g, bool* closed) {
  return BestKnownEnergy(g.file, g.runs, closed);
}

// The largest proven lower bound among a problem's runs: each bounds the
// same optimum, whichever solver's path it came from.
double GroupLowerBound(const ProblemGroup& g) {
  double lower = -std::numeric_limits<double>::infinity();
  for (const RunRecord* r : g.runs) {
    const double b = Num(r->result, "lower_bound");
    if (b > lower) lower = b;
  }
  return lower;
}

// "certified optimum" where the best feasible energy is proven within
// kCertifiedGap of the global optimum, else "best known" with its bound.
std::string BestEnergyLine(double best, bool closed, double lower) {
  std::ostringstream out;
  const double gap = (best - lower) / std::abs(best);
  if (!closed && gap <= kCertifiedGap) {
    out << "certified optimum " << G17(best) << " (gap <= " << Short(gap)
        << " to the proven lower bound " << G17(lower) << ")";
  } else {
    out << "best known energy " << G17(best)
        << (closed ? " (closed form)" : " (best feasible run)");
    if (std::isfinite(lower)) {
      out << "; proven lower bound " << G17(lower) << " (gap " << Short(gap)
          << ")";
    }
  }
  return out.str();
}

// Dolan-More ratios per solver label: each problem's median time over the
// fastest successful solver's, infinite where the solver failed.
std::map<std::string, std::vector<double>> TimeRatios(
    const std::vector<RunRecord>& records) {
  std::set<std::string> solvers;
  for (const RunRecord& r : records) solvers.insert(r.run.solver.label);
  std::map<std::string, std::vector<double>> ratios;
  for (const auto& [name, group] : ByProblem(records)) {
    bool closed = false;
    const double best = GroupBest(group, &closed);
    std::map<std::string, std::vector<double>> t;
    std::map<std::string, bool> ok;
    for (const std::string& s : solvers) ok[s] = true;
    for (const RunRecord* r : group.runs) {
      t[r->run.solver.label].push_back(Num(r->result, "wall_time_ms"));
      ok[r->run.solver.label] = ok[r->run.solver.label] && Succeeded(*r, best);
    }
    double fastest = std::numeric_limits<double>::infinity();
    for (const std::string& s : solvers) {
      if (ok[s] && t.count(s)) fastest = std::min(fastest, Median(t[s]));
    }
    for (const std::string& s : solvers) {
      ratios[s].push_back(ok[s] && t.count(s)
                              ? Median(t[s]) / fastest
                              : std::numeric_limits<double>::infinity());
    }
  }
  return ratios;
}

double FractionWithin(const std::vector<double>& ratios, double tau) {
  const double n = std::count_if(ratios.begin(), ratios.end(),
                                 [&](double x) { return x <= tau; });
  return n / ratios.size();
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0)
      return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

// For `"waypoints": "auto"` runs (a result with waypoints_minimal): per
// solver, the N its first run found and whether that N is proven minimal.
std::string FewestFootstepsLines(
    const std::map<std::string, std::vector<const RunRecord*>>& by_solver) {
  std::ostringstream out;
  for (const auto& [label, runs] : by_solver) {
    const nlohmann::json& j = runs.front()->result;
    if (!j.contains("waypoints_minimal")) continue;
    const nlohmann::json& w = j.value("waypoints", nlohmann::json::array());
    const std::string status = j.value("status", "");
    out << "- " << label << ": ";
    if (status == "converged" || status == "acceptable") {
      out << "fewest footsteps N = " << w.size() << " ("
          << (w.empty() ? 0 : w.size() - 1) << " segments)";
    } else {
      out << "no plan (" << status << ")";
    }
    out << ", minimality " << j["waypoints_minimal"].get<std::string>();
    const std::string reason = j.value("waypoints_minimal_reason", "");
    if (!reason.empty()) out << ": " << reason;
    out << "\n";
  }
  return out.str().empty() ? "" : out.str() + "\n";
}

// For runs of a problem with a robot block (a result with `robot`): per
// solver, its first run's robot metrics against the limits, and the limit
// it breaks, if any (the metrics' message).
std::string RobotLines(
    const std::map<std::string, std::vector<const RunRecord*>>& by_solver) {
  std::ostringstream out;
  for (const auto& [label, runs] : by_solver) {
    const nlohmann::json& j = runs.front()->result;
    if (!j.contains("robot") || !j["robot"].is_object()) continue;
    const nlohmann::json& r = j["robot"];
    const nlohmann::json& limits = r.value("limits", nlohmann::json::object());
    out << "- " << label << ": robot: " << r.value("steps", -1)
        << " steps, max_step " << Short(Num(r, "max_step")) << " m (step_max "
        << Short(Num(limits, "step_max")) << " m), min_foot_margin "
        << Short(Num(r, "min_foot_margin")) << " m, max_segment_depth "
        << Short(Num(r, "max_segment_depth")) << " m";
    if (limits.contains("clearance")) {
      out << " (clearance " << Short(Num(limits, "clearance")) << " m)";
    }
    const auto details = j.find("details");
    if (details != j.end() && details->is_object()) {
      const auto violation = details->find("constraint_violation");
      if (violation != details->end() && violation->is_string()) {
        out << "; breaks " << violation->get<std::string>();
      }
    }
    out << "\n";
  }
  return out.str().empty() ? "" : out.str() + "\n";
}

}  // namespace

std::string RunsCsv(const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> sorted;
  for (const RunRecord& r : records) sorted.push_back(&r);
  std::sort(
      sorted.begin(), sorted.end(), [](const RunRecord* a, const RunRecord* b) {
        return std::tie(a->run.problem, a->run.solver.label, a->run.repeat) <
               std::tie(b->run.problem, b->run.solver.label, b->run.repeat);
      });
  std::ostringstream out;
  out << "problem,solver,repeat,status,energy,length,max_penetration,"
         "max_surface_gap,lower_bound,gap,iterations,run_key,wall_time_ms\n";
  for (const RunRecord* r : sorted) {
    const nlohmann::json& j = r->result;
    out << r->run.problem << ',' << r->run.solver.label << ',' << r->run.repeat
        << ',' << j.value("status", "numerical_error") << ','
        << G17(Num(j, "energy")) << ',' << G17(Num(j, "length")) << ','
        << G17(Num(j, "max_penetration")) << ','
        << G17(Num(j, "max_surface_gap")) << ',' << G17(Num(j, "lower_bound"))
        << ',' << G17(Num(j, "gap")) << ',' << j.value("iterations", -1) << ','
        << r->run.key << ',' << G17(Num(j, "wall_time_ms")) << '\n';
  }
  return out.str();
}

double BestKnownEnergy(const std::string& problem_file,
                       const std::vector<const RunRecord*>& runs,
                       bool* closed_form) {
  *closed_form = false;
  try {
    double energy;
    // An auto-N problem's closed form would be at the first N it tries, not
    // at the N each run found.
    const Problem problem = LoadProblem(problem_file);
    if (!problem.auto_waypoints && ClosedFormOptimalEnergy(problem, &energy)) {
      *closed_form = true;
      return energy;
    }
  } catch (const InputError&) {
  }
  double best = std::numeric_limits<double>::infinity();
  for (const RunRecord* r : runs) {
    const std::string status = r->result.value("status", "");
    if ((status == "converged" || status == "acceptable") &&
        Num(r->result, "max_penetration") <= kFeasibilityTolerance) {
      best = std::min(best, Num(r->result, "energy"));
    }
  }
  return std::isfinite(best) ? best : std::nan("");
}

std::string ReportMarkdown(const std::string& suite_name,
                           const std::vector<RunRecord>& records) {
  std::ostringstream out;
  out << "# Suite `" << suite_name << "`\n\n"
      << "Every figure is computed from the waypoints (shared metrics). A run "
         "succeeds when "
         "its status is converged or acceptable, its penetration is at most "
      << kFeasibilityTolerance << " m and its energy is within " << kSuccessGap
      << " relative of the best known (the closed form where there is one, "
         "else the best "
         "feasible run). Times are wall-clock medians over repeats on this "
         "machine.\n\n";
  const auto groups = ByProblem(records);
  std::map<std::string, std::vector<double>> times;    // per solver, all runs
  std::map<std::string, std::pair<int, int>> success;  // per solver
  std::map<std::string, int> near;
  for (const auto& [name, group] : groups) {
    bool closed = false;
    const double best = GroupBest(group, &closed);
    out << "## " << name << "\n\n"
        << BestEnergyLine(best, closed, GroupLowerBound(group)) << "\n\n"
        << "| solver | status | energy | length | rel. gap | lower bound | "
           "bound gap | max_penetration | max_surface_gap | iterations | "
           "time ms (median) | time ms (min-max) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::map<std::string, std::vector<const RunRecord*>> by_solver;
    for (const RunRecord* r : group.runs)
      by_solver[r->run.solver.label].push_back(r);
    for (const auto& [label, runs] : by_solver) {
      std::vector<double> t;
      for (const RunRecord* r : runs) {
        t.push_back(Num(r->result, "wall_time_ms"));
        times[label].push_back(t.back());
        success[label].second++;
        if (Succeeded(*r, best)) success[label].first++;
        const std::string status = r->result.value("status", "");
        if ((status == "converged" || status == "acceptable") &&
            Num(r->result, "max_penetration") <= kFeasibilityTolerance &&
            Num(r->result, "energy") <= best * (1 + kNearOptimumGap)) {
          near[label]++;
        }
      }
      const nlohmann::json& j = runs.front()->result;
      const double e = Num(j, "energy");
      out << "| " << label << " | " << j.value("status", "?") << " | " << G17(e)
          << " | " << Short(Num(j, "length")) << " | "
          << Short((e - best) / std::abs(best)) << " | "
          << G17(Num(j, "lower_bound")) << " | " << Short(Num(j, "gap"))
          << " | " << Short(Num(j, "max_penetration")) << " | "
          << Short(Num(j, "max_surface_gap")) << " | "
          << j.value("iterations", -1) << " | " << Short(Median(t)) << " | "
          << Short(*std::min_element(t.begin(), t.end())) << "-"
          << Short(*std::max_element(t.begin(), t.end())) << " |\n";
    }
    out << "\n" << FewestFootstepsLines(by_solver) << RobotLines(by_solver);
  }
  out << "## Overall\n\nShifted geometric mean of time with a shift of 1 "
         "ms.\n\n"
      << "| solver | success | feasible and within 10 % | shifted geo. mean ms "
         "|\n"
      << "|---|---|---|---|\n";
  for (const auto& [label, t] : times) {
    double s = 0;
    for (double x : t) s += std::log(x + 1.0);
    out << "| " << label << " | " << success[label].first << "/"
        << success[label].second << " | " << near[label] << "/"
        << success[label].second << " | " << Short(std::exp(s / t.size()) - 1.0)
        << " |\n";
  }
  out << "\nPerformance profile (Dolan-More): fraction of problems each solver "
         "solves "
         "within tau times the fastest successful solver's median time "
         "(`time_profile.csv` has the full curve).\n\n| solver |";
  const double taus[] = {1, 2, 4, 10, 100, 1000};
  for (double tau : taus) out << " tau=" << tau << " |";
  out << "\n|---|";
  for (size_t i = 0; i < 6; ++i) out << "---|";
  out << "\n";
  for (const auto& [solver, ratios] : TimeRatios(records)) {
    out << "| " << solver << " |";
    for (double tau : taus)
      out << " " << Short(FractionWithin(ratios, tau)) << " |";
    out << "\n";
  }
  return out.str();
}

std::string ProfileCsv(const std::vector<RunRecord>& records) {
  const std::map<std::string, std::vector<double>> ratios = TimeRatios(records);
  std::set<double> taus = {1.0};
  for (const auto& [s, v] : ratios) {
    for (double x : v) {
      if (std::isfinite(x)) taus.insert(x);
    }
  }
  std::ostringstream out;
  out << "tau,solver,fraction\n";
  for (double tau : taus) {
    for (const auto& [s, v] : ratios) {
      out << G17(tau) << ',' << s << ',' << G17(FractionWithin(v, tau)) << '\n';
    }
  }
  return out.str();
}

nlohmann::json SummaryJson(const std::string& suite_name,
                           const std::vector<RunRecord>& records, int jobs) {
  char host[256] = "unknown";
  gethostname(host, sizeof host);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  nlohmann::json j = BuildInfo();
  j["suite"] = suite_name;
  j["host"] = host;
  j["cpu"] = CpuModel();
  j["cores"] = std::thread::hardware_concurrency();
  j["date"] = date;
  j["jobs"] = jobs;
  j["runs"] = records.size();
  // Every backend is deterministic: no random seed is drawn. The seed
  // recorded is the one any randomised option would use.
  j["seeds"] = {
      {"base_seed", 0},
      {"note", "all solvers are deterministic; repeats differ only in timing"}};
  nlohmann::json limits = nlohmann::json::object();
  for (const RunRecord& r : records) {
    for (const auto& [k, v] : r.run.solver.set) {
      if (k == "max_time_s" || k == "max_iterations")
        limits[r.run.solver.label][k] = v;
    }
  }
  j["limits"] = limits;
  return j;
}

void WriteTables(const std::string& dir, const std::string& suite_name,
                 const std::vector<RunRecord>& records, int jobs) {
  WriteFileAtomically(dir + "/runs.csv", RunsCsv(records));
  WriteFileAtomically(dir + "/time_profile.csv", ProfileCsv(records));
  WriteFileAtomically(dir + "/report.md", ReportMarkdown(suite_name, records));
  WriteFileAtomically(dir + "/summary.json",
                      DumpJson(SummaryJson(suite_name, records, jobs)));
}

}  // namespace bladepath::compare
