// Certificates (problems/certify): they check, and tampering is caught.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::SourcePath;

nlohmann::json MiddleCertificate(CertifyResult* result = nullptr) {
  const Problem p = LoadProblem(SourcePath("problems/middle.json"));
  const CertifyResult r = Certify(p);
  EXPECT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
  if (result) *result = r;
  return r.certificate;
}

TEST(CertifyCheck, MiddleCertificateChecks) {
  CertifyResult r;
  const nlohmann::json c = MiddleCertificate(&r);
  const CheckResult k = CheckCertificate(c);
  ASSERT_TRUE(k.valid) << k.reason;
  EXPECT_EQ(k.lower_bound, r.lower_bound);
  EXPECT_LE(k.lower_bound, r.upper_bound);
  EXPECT_LE((r.upper_bound - r.lower_bound) / r.upper_bound, 1e-6);
  // Round trip through text, as --out and --check do.
  const CheckResult t = CheckCertificate(nlohmann::json::parse(c.dump()));
  EXPECT_TRUE(t.valid) << t.reason;
  EXPECT_EQ(t.lower_bound, k.lower_bound);
}

TEST(CertifyCheck, RejectsAChangedMultiplier) {
  const nlohmann::json c = MiddleCertificate();
  int changed = 0;
  for (size_t l = 0; l < c["leaves"].size() && changed < 12; ++l) {
    const nlohmann::json& leaf = c["leaves"][l];
    if (leaf.contains("kind")) continue;
    for (size_t i = 0; i < leaf["multipliers"].size(); ++i) {
      const double v = leaf["multipliers"][i].get<double>();
      if (!(v > 1e-6)) continue;
      for (double factor : {1.5, 0.5}) {
        nlohmann::json bad = c;
        bad["leaves"][l]["multipliers"][i] = v * factor;
        EXPECT_FALSE(CheckCertificate(bad).valid)
            << "leaf " << l << " waypoint " << i << " x" << factor;
      }
      ++changed;
      break;
    }
  }
  EXPECT_GT(changed, 0);
}

TEST(CertifyCheck, RejectsADroppedLeafAndABrokenTree) {
  const nlohmann::json c = MiddleCertificate();
  for (size_t l = 0; l < c["leaves"].size(); l += 7) {
    nlohmann::json bad = c;
    bad["leaves"].erase(l);
    const CheckResult k = CheckCertificate(bad);
    EXPECT_FALSE(k.valid) << "leaf " << l << " dropped";
  }
  // A branched node that lost a child (and that child's leaf proof).
  nlohmann::json bad = c;
  nlohmann::json& root = bad["tree"][0];
  ASSERT_GE(root["branch"].get<int>(), 0);
  root["children"].erase(root["children"].size() - 1);
  EXPECT_FALSE(CheckCertificate(bad).valid);
  // A claimed bound above what the leaves prove.
  bad = c;
  bad["claimed_lower_bound"] = c["claimed_lower_bound"].get<double>() * 1.001;
  EXPECT_FALSE(CheckCertificate(bad).valid);
  // A different problem (the goal moved) under the same proof.
  bad = c;
  bad["problem"]["waypoints"] = c["problem"]["waypoints"].get<int>() + 1;
  EXPECT_FALSE(CheckCertificate(bad).valid);
}

TEST(CertifyCheck, RejectsAnInflatedBallLeaf) {
  const nlohmann::json c = MiddleCertificate();
  int tampered = 0;
  for (size_t l = 0; l < c["leaves"].size() && tampered < 5; ++l) {
    if (!c["leaves"][l].contains("kind")) continue;
    nlohmann::json bad = c;
    // A ball far larger than the one proven: its face is then inside it.
    bad["leaves"][l]["bound"] = 1e3 * c["leaves"][l]["bound"].get<double>();
    EXPECT_FALSE(CheckCertificate(bad).valid) << "leaf " << l;
    ++tampered;
  }
  EXPECT_GT(tampered, 0);
}

TEST(CertifyCheck, LoftedBladeIsNotCertifiable) {
  const Problem p =
      LoadProblem(SourcePath("problems/blades/suction-side-N25.json"));
  const CertifyResult r = Certify(p);
  EXPECT_EQ(r.status, CertifyStatus::kNotCertifiable);
  EXPECT_NE(r.reason.find("not a quadric"), std::string::npos) << r.reason;
  EXPECT_FALSE(std::isfinite(r.lower_bound));
  EXPECT_TRUE(r.certificate.is_null());
}

// Its output file is per process: ctest runs this binary's tests in
// parallel processes that share the temporary directory.
int RunCli(const std::string& args, std::string* out) {
  const std::string file = ::testing::TempDir() + "certify_cli_out_" +
                           std::to_string(getpid()) + ".txt";
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " >" + file + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return WEXITSTATUS(status);
}

TEST(CertifyCheck, CommandLine) {
  const std::string dir = ::testing::TempDir();
  const std::string cert = dir + "certify_middle.json";
  std::remove(cert.c_str());
  std::string out;
  ASSERT_EQ(
      RunCli("certify " + SourcePath("problems/middle.json") + " --out " + cert,
             &out),
      0)
      << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["status"], "certified");
  EXPECT_LE(j["gap"].get<double>(), 1e-6);
  EXPECT_EQ(j["waypoints"].size(), 18u);
  EXPECT_EQ(RunCli("certify --check " + cert, &out), 0) << out;
  // Tampered: one leaf dropped.
  nlohmann::json c = nlohmann::json::parse(std::ifstream(cert));
  c["leaves"].erase(0);
  const std::string bad = dir + "certify_bad.json";
  std::ofstream(bad) << c.dump();
  EXPECT_EQ(RunCli("certify --check " + bad, &out), 3) << out;
  EXPECT_FALSE(nlohmann::json::parse(out)["valid"].get<bool>());
  // Invalid input: exit 2, one line naming the field, nothing written.
  const std::string none = dir + "certify_none.json";
  std::remove(none.c_str());
  EXPECT_EQ(RunCli("certify " + SourcePath("problems/middle.json") +
                       " --tol 2 --out " + none,
                   &out),
            2);
  EXPECT_NE(out.find("--tol"), std::string::npos) << out;
  EXPECT_FALSE(std::ifstream(none).good());
}

// A cylinder wrap of pi: closed by polar leaves (polar.h), which the
// output counts and the certificate holds; --check verifies it.
TEST(CertifyCheck, CommandLinePolarLeaves) {
  const std::string dir = ::testing::TempDir();
  const std::string problem = dir + "certify_wrap_pi.json";
  std::ofstream(problem)
      << testing::CylinderProblemJson(0.95, M_PI, 2.0, 22, "on_surface").dump();
  const std::string cert = dir + "certify_wrap_pi_cert.json";
  std::remove(cert.c_str());
  std::string out;
  ASSERT_EQ(RunCli("certify " + problem + " --out " + cert, &out), 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_GT(j["polar_leaves"].get<long>(), 0);
  EXPECT_EQ(j["spatial_splits"].get<long>(), 0);
  const nlohmann::json c = nlohmann::json::parse(std::ifstream(cert));
  EXPECT_EQ(c["version"], kCertificateVersion);
  long polar = 0;
  for (const nlohmann::json& leaf : c["leaves"]) {
    polar += leaf.value("kind", "") == "polar";
  }
  EXPECT_EQ(polar, j["polar_leaves"].get<long>());
  EXPECT_EQ(RunCli("certify --check " + cert, &out), 0) << out;
  EXPECT_TRUE(nlohmann::json::parse(out)["valid"].get<bool>());
}

}  // namespace
}  // namespace bladepath::certify
