// Usage: virtual_solid VIRTUAL.json PROBLEM.json RESULT.json MAX_TIME_S
//                      START GOAL
// The branch and bound on PROBLEM with its solid replaced by VIRTUAL's (a
// solid inside PROBLEM's, make_lens.py): wherever the virtual solid lies
// inside the real one, every path outside the real solid is outside the
// virtual one, so the virtual optimum bounds the real one from below.
// START and GOAL (JSON arrays) are points on the virtual solid's boundary,
// used only to pass the problem file's validation; the search runs from
// PROBLEM's own ends with RESULT's path as incumbent.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "problems/certify/branch_bound.h"
#include "problems/metrics.h"
#include "problems/problem.h"
using namespace bladepath;
int main(int argc, char** argv) {
  std::ifstream in(argv[1]);
  nlohmann::json j = nlohmann::json::parse(in);
  const Problem real = LoadProblem(argv[2]);
  std::ifstream rin(argv[3]);
  nlohmann::json r = nlohmann::json::parse(rin);
  const double t = argc > 4 ? std::atof(argv[4]) : 10;
  // endpoints moved onto the virtual boundary only to pass validation
  j["start"] = {0.0, 0.0, 0.0};
  j["goal"] = {0.0, 0.0, 2.0};
  if (argc > 5) {
    j["start"] = nlohmann::json::parse(argv[5]);
    j["goal"] = nlohmann::json::parse(argv[6]);
  }
  j["feasibility"] = "outside";
  Problem p = ParseProblem(j);
  p.start = real.start;
  p.goal = real.goal;
  Path x(real.num_waypoints, 3);
  for (int i = 0; i < real.num_waypoints; ++i)
    for (int c = 0; c < 3; ++c) x(i, c) = r["waypoints"][i][c];
  certify::BranchBoundOptions o;
  o.max_time_s = t;
  o.incumbent = x;
  const certify::BranchBoundResult b = certify::BranchAndBound(p, o);
  std::printf(
      "real E %.10g  virtual: status %s lower %.10g upper %.10g nodes %ld\n",
      PathEnergy(x), certify::CertifyStatusName(b.status), b.lower_bound,
      b.upper_bound, b.nodes);
}
