// The bladepath command line: exit codes, one-line errors, outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace bladepath {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun RunCli(const std::string& args) {
  // ctest runs test cases in parallel processes: one stderr file each.
  static int calls = 0;
  const std::string err_file = ::testing::TempDir() + "/cli_err." +
                               std::to_string(getpid()) + "." +
                               std::to_string(calls++) + ".txt";
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " 2>" + err_file;
  FILE* pipe = popen(cmd.c_str(), "r");
  CliRun run{-1, "", ""};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
    run.out.append(buf.data(), n);
  const int status = pclose(pipe);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  {
    std::ifstream in(err_file);
    run.err.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::remove(err_file.c_str());
  return run;
}

std::string Part(const std::string& name) {
  return testing::SourcePath("problems/" + name + ".json");
}

// The files WriteTemp wrote, removed when the test program exits.
struct TempFiles {
  std::vector<std::string> paths;
  ~TempFiles() {
    for (const std::string& p : paths) std::filesystem::remove_all(p);
  }
};

// A path of this process's own in the test directory, removed at exit.
std::string TempPath(const std::string& name) {
  static TempFiles written;
  const std::string path =
      ::testing::TempDir() + "/" + std::to_string(getpid()) + "." + name;
  std::filesystem::remove_all(path);
  written.paths.push_back(path);
  return path;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(Cli, DescribePrintsFacesAndCurvatures) {
  const CliRun r = RunCli("describe " + Part("middle") + " --as-quadrics");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["M"], 6);
  EXPECT_EQ(j["faces"].size(), 6u);
  EXPECT_EQ(j["problem"]["solid"]["type"], "quadrics");
  EXPECT_LE(j["start_distance"].get<double>(), 1e-9);
}

TEST(Cli, SolveExitCodeThreeForUnsuccessfulStatusButWritesResult) {
  const std::string out = TempPath("straight.json");
  const CliRun r =
      RunCli("solve " + Part("root") + " --solver straight --out " + out);
  EXPECT_EQ(r.code, 3) << r.err;  // the straight line passes through the solid
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_GT(j["max_penetration"].get<double>(), 0.1);
}

TEST(Cli, InvalidInputExitsTwoWithOneLineNamingTheField) {
  struct Case {
    std::string args, needle;
  };
  const std::string bad_json = WriteTemp("bad.json", "{\"name\": \"x\", ");
  const std::string typo = WriteTemp(
      "typo.json",
      R"({"name":"t","solid":{"type":"cylinder","radius":1,"z_min":0,"z_max":3},
          "start":[1,0,0.5],"goal":[-1,0,2.5],"waypoints":10,"feasibilty":"outside"})");
  const std::vector<Case> cases = {
      {"solve " + bad_json + " --solver straight", "not valid JSON"},
      {"solve " + typo + " --solver straight", "feasibilty"},
      {"solve " + Part("root") + " --solver nope", "solver"},
      {"solve " + Part("root") + " --solver straight --set bogus=1", "bogus"},
      {"solve " + Part("root") + " --solver straight --set max_iterations",
       "--set"},
      {"solve " + Part("root") + " --solver straight --init /nonexistent.json",
       "--init"},
      {"solve /nonexistent/problem.json --solver straight", "cannot open"},
      {"describe", "problem"},
      {"frobnicate", "frobnicate"},
  };
  for (const Case& c : cases) {
    const std::string out = TempPath("never.json");
    const bool solve = c.args.rfind("solve", 0) == 0;
    const CliRun r = RunCli(c.args + (solve ? " --out " + out : ""));
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(std::ifstream(out).good()) << "partial output for " << c.args;
  }
}

TEST(Cli, InitWithWrongWaypointCountIsRejected) {
  const CliRun first = RunCli("solve " + Part("middle") + " --solver straight");
  const std::string init = WriteTemp("init.json", first.out);
  const CliRun r =
      RunCli("solve " + Part("root") + " --solver straight --init " + init);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--init.waypoints"), std::string::npos) << r.err;
}

TEST(Cli, SameInputGivesIdenticalResultApartFromTiming) {
  auto strip = [](const std::string& text) {
    nlohmann::json j = nlohmann::json::parse(text);
    j.erase("wall_time_ms");
    return j.dump();
  };
  const CliRun a = RunCli("solve " + Part("tip") + " --solver straight");
  const CliRun b = RunCli("solve " + Part("tip") + " --solver straight");
  EXPECT_EQ(strip(a.out), strip(b.out));
}

TEST(Cli, ExportWritesSurfaceAndPathsForParaView) {
  const CliRun solved = RunCli("solve " + Part("root") + " --solver straight");
  ASSERT_FALSE(solved.out.empty()) << solved.err;  // straight: exit 0 or 3
  const std::string result = WriteTemp("export-result.json", solved.out);
  const std::string vtp = TempPath("export.vtp");
  const CliRun r = RunCli("export " + Part("root") + " " + result + " --vtk " +
                          vtp + " --cells 16");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(vtp);
  const std::string xml(std::istreambuf_iterator<char>(in), {});
  EXPECT_NE(xml.find("<VTKFile type=\"PolyData\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfLines=\"1\""), std::string::npos);
  EXPECT_NE(xml.find("</VTKFile>"), std::string::npos);
}

TEST(Cli, ExportRejectsAResultOfAnotherProblem) {
  const CliRun solved = RunCli("solve " + Part("tip") + " --solver straight");
  const std::string result = WriteTemp("export-tip.json", solved.out);
  const std::string vtp = TempPath("export-never.vtp");
  const CliRun r =
      RunCli("export " + Part("root") + " " + result + " --vtk " + vtp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(result + ": problem"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::ifstream(vtp).good());
}

std::string Blade(const std::string& file) {
  return testing::SourcePath("problems/blades/windio/" + file);
}

TEST(Cli, BladeTableHasEveryRegionAndSide) {
  const CliRun r =
      RunCli("blade table " + Blade("IEA-15-240-RWT.windIO2.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  int rows = 0;
  double root_end = -1.0, middle_pressure_kmax = -1.0;
  std::stringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    char region[32], side[32];
    double s0, s1, kmin, kmax, at[4];
    if (std::sscanf(line.c_str(),
                    "| %31s | %lf-%lf | %31s | %lf | %lf, %lf | %lf | %lf, "
                    "%lf |",
                    region, &s0, &s1, side, &kmin, &at[0], &at[1], &kmax,
                    &at[2], &at[3]) != 10) {
      continue;
    }
    ++rows;
    EXPECT_LE(kmin, kmax) << line;
    // Each extreme lies in its region, on the side short of the trailing
    // edge's corner.
    for (int i : {0, 2}) {
      EXPECT_GE(at[i], s0) << line;
      EXPECT_LE(at[i], s1) << line;
      EXPECT_LE(at[i + 1], 0.99) << line;
    }
    if (std::string(region) == "root") root_end = s1;
    if (std::string(region) == "middle" && std::string(side) == "pressure") {
      middle_pressure_kmax = kmax;
    }
  }
  EXPECT_EQ(rows, 8) << r.out;
  // IEA-15's root is circular within 2 % for its first ~4.6 m of 117 m,
  // and its leading edge (radius about chord / 48) curves ~23 1/m.
  EXPECT_GT(root_end * 117.0, 3.0);
  EXPECT_LT(root_end * 117.0, 6.0);
  EXPECT_GT(middle_pressure_kmax, 10.0);
  EXPECT_LT(middle_pressure_kmax, 50.0);
}

TEST(Cli, BladeFitWritesProblemsThatLoad) {
  const std::string out = TempPath("fit");
  const CliRun r = RunCli("blade fit " + Blade("IEA-3.4-130-RWT.windIO1.yaml") +
                          " --name t --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json fit = nlohmann::json::parse(r.out);
  ASSERT_EQ(fit["parts"].size(), 3u);
  for (const nlohmann::json& part : fit["parts"]) {
    const std::string name = part["part"];
    // The idealisation is coarse but of the blade's size, not wild.
    EXPECT_LT(part["rms_error_m"].get<double>(), 0.5) << name;
    EXPECT_LE(part["rms_error_m"].get<double>(),
              part["max_error_m"].get<double>());
    for (const char* kind : {"-loft.json", "-idealised.json"}) {
      const CliRun d = RunCli("describe " + out + "/" + name + kind);
      EXPECT_EQ(d.code, 0) << name << kind << ": " << d.err;
    }
  }
  EXPECT_EQ(fit["parts"][0]["shape"], "cylinder");
  // The root cylinder of a 2.6 m root chord.
  EXPECT_NEAR(fit["parts"][0]["fitted"]["radius"].get<double>(), 1.3, 0.05);
}

TEST(Cli, BladeFitRejectsABadBandAndWritesNothing) {
  const std::string out = TempPath("fit-never");
  const CliRun r = RunCli("blade fit " + Blade("IEA-3.4-130-RWT.windIO1.yaml") +
                          " --band 2 --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--band"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::ifstream(out + "/fit.json").good());
}

TEST(Cli, BladeFitNamesAnOutputItCannotWrite) {
  // A regular file where the output directory should be.
  const std::string file = TempPath("fit-file");
  std::ofstream(file) << "x";
  const CliRun r = RunCli("blade fit " + Blade("IEA-3.4-130-RWT.windIO1.yaml") +
                          " --out " + file + "/sub");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out " + file + "/sub"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, BladeFitNamesProblemsAfterTheBladeByDefault) {
  const std::string out = TempPath("fit-default");
  const CliRun r = RunCli("blade fit " + Blade("IEA-3.4-130-RWT.windIO1.yaml") +
                          " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out + "/root-loft.json");
  const nlohmann::json problem = nlohmann::json::parse(in);
  EXPECT_EQ(problem["name"], "IEA-3-4-130-RWT-windIO1-root-loft");
}

}  // namespace
}  // namespace bladepath
