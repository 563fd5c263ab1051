// certify: a proven lower bound on a problem's optimum, and its re-check.
#include <cmath>
#include <iostream>
#include <memory>

#include "apps/cli_common.h"
#include "problems/certify/branch_bound.h"
#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/result_io.h"

namespace bladepath {
namespace {

nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

int RunCheck(const std::string& file) {
  const certify::CheckResult c = certify::CheckCertificateFile(file);
  nlohmann::json j;
  j["valid"] = c.valid;
  j["lower_bound"] = c.valid ? Number(c.lower_bound) : nlohmann::json(nullptr);
  if (!c.valid) j["reason"] = c.reason;
  j["leaves"] = c.leaves;
  j["wall_time_ms"] = c.wall_time_ms;
  std::cout << DumpJson(j) << std::flush;
  return c.valid ? kExitOk : kExitUnsuccessful;
}

}  // namespace

void AddCertifyCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "certify",
      "Prove a lower bound on a problem's optimum (or --check a certificate)");
  struct Args {
    std::vector<std::string> files;
    double tol = 1e-6;
    double max_time_s = 30.0;
    std::string out, check;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("files", args->files,
                  "PROBLEM.json [RESULT.json]: the problem and optionally a "
                  "result whose path gives the first upper bound");
  cmd->add_option("--tol", args->tol, "Relative gap to prove (default 1e-6)");
  cmd->add_option("--max-time-s", args->max_time_s,
                  "Time limit in seconds (default 30)");
  cmd->add_option("--out", args->out,
                  "Write the certificate JSON here (atomically)");
  cmd->add_option("--check", args->check,
                  "Re-verify a certificate instead (no optimiser)");
  cmd->callback([args, exit_code] {
    if (!args->check.empty()) {
      if (!args->files.empty()) {
        throw InputError("--check", "takes no problem file");
      }
      *exit_code = RunCheck(args->check);
      return;
    }
    if (args->files.empty() || args->files.size() > 2) {
      throw InputError("files", "expected PROBLEM.json [RESULT.json]");
    }
    if (!(args->tol > 0.0 && args->tol < 1.0)) {
      throw InputError("--tol", "must be in (0, 1)");
    }
    if (!(args->max_time_s > 0.0)) {
      throw InputError("--max-time-s", "must be positive");
    }
    const Problem problem = LoadProblem(args->files[0]);
    certify::BranchBoundOptions options;
    options.tol = args->tol;
    options.max_time_s = args->max_time_s;
    if (args->files.size() == 2) {
      options.incumbent = LoadInitialPath(args->files[1], problem, "RESULT");
    }
    const certify::CertifyResult r =
        certify::Certify(problem, options, !args->out.empty());
    nlohmann::json j;
    j["problem"] = problem.name;
    j["lower_bound"] = Number(r.lower_bound);
    j["upper_bound"] = Number(r.upper_bound);
    const double gap = (r.upper_bound - r.lower_bound) / r.upper_bound;
    j["gap"] = Number(gap);
    j["certified"] = r.status == certify::CertifyStatus::kCertified;
    j["status"] = certify::CertifyStatusName(r.status);
    if (!r.reason.empty()) j["reason"] = r.reason;
    j["method"] = r.method;
    j["inscribed_lower_bound"] = Number(r.inscribed_lower_bound);
    j["nodes"] = r.nodes;
    j["spatial_splits"] = r.spatial_splits;
    j["range_splits"] = r.range_splits;
    j["polar_leaves"] = r.polar_leaves;
    j["newton_steps"] = r.newton_steps;
    j["wall_time_ms"] = r.wall_time_ms;
    j["cpu_time_ms"] = r.cpu_time_ms;
    nlohmann::json points = nlohmann::json::array();
    for (Eigen::Index i = 0; i < r.best_path.rows(); ++i) {
      points.push_back(
          {r.best_path(i, 0), r.best_path(i, 1), r.best_path(i, 2)});
    }
    j["waypoints"] = points;
    if (!args->out.empty()) {
      if (!r.certificate.is_object()) {
        throw InputError("--out",
                         "no certificate for this method: " + r.method);
      }
      WriteFileAtomically(args->out, DumpJson(r.certificate));
    }
    std::cout << DumpJson(j) << std::flush;
    *exit_code = r.status == certify::CertifyStatus::kCertified
                     ? kExitOk
                     : kExitUnsuccessful;
  });
}

}  // namespace bladepath
