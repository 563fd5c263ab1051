// blade table and blade fit: the paper's Table 1 and its idealised parts,
// from a windIO blade.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "apps/cli_common.h"
#include "problems/blade/blade_curvature.h"
#include "problems/blade/blade_regions.h"
#include "problems/blade/blade_solid.h"
#include "problems/blade/windio.h"
#include "problems/result_io.h"

namespace bladepath {
namespace {

namespace fs = std::filesystem;

struct BladeArgs {
  std::string file, out, name;
  RegionOptions regions;
  int refine = 1;      // curvature lattice refinement
  double band = 0.05;  // span width of the fitted middle band
};

void AddRegionOptions(CLI::App* cmd, BladeArgs* args) {
  cmd->add_option("blade", args->file, "windIO file (YAML)")->required();
  cmd->add_option("--root-tolerance", args->regions.root_tolerance,
                  "Root: sections whose radius spread / mean radius is at "
                  "most this");
  cmd->add_option("--tip-start", args->regions.tip_start,
                  "Span s where the tip region begins");
}

std::shared_ptr<const Solid> WholeBlade(const std::string& file) {
  const BladeOuterShape shape = ReadWindioBlade(file);
  return MakeBladeSolid(shape, 0.0, 1.0, "blade");
}

// The nearest point of a solid's boundary among its faces' nearest points
// that lie on the solid (the fitted parts' start and goal).
Vec3 OntoBoundary(const Solid& solid, const Vec3& p) {
  Vec3 best = p;
  double best_d = 1e300;
  for (int m = 0; m < solid.num_faces(); ++m) {
    Vec3 q;
    if (!solid.face(m).NearestSurfacePoint(p, &q)) continue;
    if (solid.BoundaryDistance(q) > 1e-9 * solid.bounding_box().Diagonal()) {
      continue;
    }
    if ((q - p).norm() < best_d) best_d = (q - p).norm(), best = q;
  }
  return best;
}

// A problem-name prefix from a file stem: letters, digits and '-' kept,
// anything else '-'.
std::string NameOf(const std::string& stem) {
  std::string name = stem;
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '-';
  }
  return name.empty() ? "blade" : name;
}

// Every number of a fit's output to 12 significant digits. The fits sum
// thousands of samples, and another libm or BLAS kernel moves their last
// digits (1e-15 relative); the problems written from them, and so the
// solves, would follow. Rounded, they are the same on any machine unless a
// value falls within that noise of a rounding boundary.
constexpr int kFitDigits = 12;
void RoundNumbers(nlohmann::json* j) {
  if (j->is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*g", kFitDigits, j->get<double>());
    *j = std::strtod(text, nullptr);
  } else if (j->is_structured()) {
    for (auto& item : *j) RoundNumbers(&item);
  }
}

int Waypoints(const Vec3& a, const Vec3& b) {
  // The robot's 0.15 m step over a surface path taken as 1.25 x the chord.
  return static_cast<int>(std::ceil(1.25 * (b - a).norm() / 0.15)) + 1;
}

nlohmann::json FitPart(const BladeLoftFace& loft, const Solid& blade,
                       const std::string& part, double s0, double s1,
                       const std::string& yaml_rel, const std::string& prefix,
                       std::map<std::string, std::string>* files) {
  const std::vector<SurfaceSection> sections =
      SampleSections(loft, s0, s1, 21, 48);
  const FittedPart fit = part == "root"     ? FitRootCylinder(sections)
                         : part == "middle" ? FitMiddleBand(sections)
                                            : FitTipCone(sections);
  const double ds = s1 - s0;
  const nlohmann::json start = {
      {"s", s0 + 0.2 * ds}, {"side", "suction"}, {"x_c", 0.4}};
  const nlohmann::json goal = {
      {"s", s0 + 0.8 * ds}, {"side", "pressure"}, {"x_c", 0.7}};
  const Vec3 a = BladeSurfacePoint(blade, start, "start");
  const Vec3 b = BladeSurfacePoint(blade, goal, "goal");
  const int n = Waypoints(a, b);
  const nlohmann::json loft_problem = {
      {"name", prefix + part + "-loft"},
      {"solid",
       {{"type", "windio_blade"}, {"file", yaml_rel}, {"span", {s0, s1}}}},
      {"start", start},
      {"goal", goal},
      {"waypoints", n},
      {"feasibility", "outside"}};
  const Vec3 offset(fit.fitted["offset"][0], fit.fitted["offset"][1],
                    fit.fitted["offset"][2]);
  const std::shared_ptr<const Solid> ideal = MakeSolid(fit.solid);
  const Vec3 ia = OntoBoundary(*ideal, a - offset);
  const Vec3 ib = OntoBoundary(*ideal, b - offset);
  const nlohmann::json ideal_problem = {{"name", prefix + part + "-idealised"},
                                        {"solid", fit.solid},
                                        {"start", {ia[0], ia[1], ia[2]}},
                                        {"goal", {ib[0], ib[1], ib[2]}},
                                        {"waypoints", n},
                                        {"feasibility", "outside"}};
  nlohmann::json loft_rounded = loft_problem, ideal_rounded = ideal_problem;
  RoundNumbers(&loft_rounded);
  RoundNumbers(&ideal_rounded);
  (*files)[part + "-loft.json"] = DumpJson(loft_rounded);
  (*files)[part + "-idealised.json"] = DumpJson(ideal_rounded);
  return {{"part", part},
          {"shape", fit.shape},
          {"span", {s0, s1}},
          {"fitted", fit.fitted},
          {"max_error_m", fit.max_error},
          {"rms_error_m", fit.rms_error},
          {"samples", fit.samples},
          {"start_moved_m", (ia + offset - a).norm()},
          {"goal_moved_m", (ib + offset - b).norm()}};
}

}  // namespace

void AddBladeCommands(CLI::App& app, int* exit_code) {
  CLI::App* blade = app.add_subcommand(
      "blade", "Real blades: the paper's Table 1 and its idealised parts");
  blade->require_subcommand(1);

  auto table = std::make_shared<BladeArgs>();
  CLI::App* t = blade->add_subcommand(
      "table", "k_min and k_max per region and side of a windIO blade");
  AddRegionOptions(t, table.get());
  t->add_option("--refine", table->refine,
                "Curvature lattice refinement (1: 500 stations per unit "
                "span, 48 points a side)")
      ->check(CLI::Range(1, 16));
  t->callback([table, exit_code] {
    const auto solid = WholeBlade(table->file);
    const BladeLoftFace& loft = LoftOf(*solid, "blade");
    CurvatureLattice lattice;
    lattice.spans_per_unit *= table->refine;
    lattice.points_per_side *= table->refine;
    const std::vector<BladeRegion> regions = FindRegions(loft, table->regions);
    std::printf(
        "| region | span | side | k_min (1/m) | at s, x_c | k_max (1/m) | at "
        "s, x_c |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const BladeRegion& r : regions) {
      for (const SideCurvature& k : SideCurvatures(loft, r.s0, r.s1, lattice)) {
        std::printf(
            "| %s | %.4g-%.4g | %s | %.6g | %.4g, %.4g | %.6g | %.4g, "
            "%.4g |\n",
            r.name.c_str(), r.s0, r.s1, k.side.c_str(), k.min.k, k.min.s,
            k.min.x_c, k.max.k, k.max.s, k.max.x_c);
      }
    }
    std::printf(
        "\nTrailing-edge corners (x_c > %g left out of the sides above):\n\n"
        "| region | gap (m) | interior angle (deg) | sharpest at s |\n"
        "|---|---|---|---|\n",
        1.0 - lattice.te_band);
    for (const BladeRegion& r : regions) {
      const TrailingEdgeCorners t =
          TrailingEdgeCornersOf(loft, r.s0, r.s1, lattice);
      std::printf("| %s | %.4g-%.4g | %.4g-%.4g | %.4g |\n", r.name.c_str(),
                  t.gap_min, t.gap_max, t.angle_min, t.angle_max,
                  t.s_angle_min);
    }
    *exit_code = kExitOk;
  });

  auto fit = std::make_shared<BladeArgs>();
  CLI::App* f = blade->add_subcommand(
      "fit",
      "Write the paper's idealised parts fitted to a windIO blade, "
      "and the same problems on the blade itself");
  AddRegionOptions(f, fit.get());
  f->add_option("--out", fit->out, "Output directory")->required();
  f->add_option("--name", fit->name,
                "Prefix of the problems' names, e.g. the turbine");
  f->add_option("--band", fit->band,
                "Span width of the middle band, centred in the middle region");
  f->callback([fit, exit_code] {
    if (!(fit->band > 0.0 && fit->band < 1.0)) {
      throw InputError("--band", "must be between 0 and 1");
    }
    // The output first: a fit that cannot be written is not worth making.
    const std::string out_field = "--out " + fit->out;
    try {
      fs::create_directories(fit->out);
    } catch (const fs::filesystem_error& e) {
      throw InputError(out_field, e.code().message());
    }
    {
      const std::string probe = fit->out + "/.bladepath-write-test";
      if (!std::ofstream(probe).good()) {
        throw InputError(out_field, "cannot write into the directory");
      }
      fs::remove(probe);
    }
    const auto solid = WholeBlade(fit->file);
    const BladeLoftFace& loft = LoftOf(*solid, "blade");
    const std::vector<BladeRegion> regions = FindRegions(loft, fit->regions);
    const std::string yaml_rel =
        fs::relative(fs::absolute(fit->file), fs::absolute(fit->out)).string();
    const double mid = 0.5 * (regions[2].s0 + regions[2].s1);
    // Without --name, the blade file's stem names the problems, so that the
    // fits of two blades do not share problem names.
    const std::string prefix =
        (fit->name.empty() ? NameOf(fs::path(fit->file).stem().string())
                           : fit->name) +
        "-";
    std::map<std::string, std::string> files;  // written once all fits hold
    nlohmann::json parts = nlohmann::json::array();
    parts.push_back(FitPart(loft, *solid, "root", regions[0].s0, regions[0].s1,
                            yaml_rel, prefix, &files));
    parts.push_back(FitPart(loft, *solid, "middle", mid - 0.5 * fit->band,
                            mid + 0.5 * fit->band, yaml_rel, prefix, &files));
    parts.push_back(FitPart(loft, *solid, "tip", regions[3].s0, regions[3].s1,
                            yaml_rel, prefix, &files));
    nlohmann::json summary = {{"blade", yaml_rel}, {"parts", parts}};
    for (const BladeRegion& r : regions) {
      summary["regions"].push_back({{"name", r.name}, {"span", {r.s0, r.s1}}});
    }
    RoundNumbers(&summary);
    files["fit.json"] = DumpJson(summary);
    for (const auto& [name, text] : files) {
      try {
        WriteFileAtomically(fit->out + "/" + name, text);
      } catch (const std::exception& e) {
        throw InputError(out_field + "/" + name, e.what());
      }
    }
    std::cout << DumpJson(summary);
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath
