#include "problems/blade/windio.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "problems/blade/windio_airfoil.h"
#include "problems/blade/windio_fields.h"
#include "problems/blade/windio_text.h"
#include "problems/blade/yaml_tree.h"
#include "problems/json_fields.h"
#include "problems/types.h"

namespace bladepath {
namespace {

using windio::Child;
using windio::Has;
using windio::Index;
using windio::Kind;
using windio::Number;
using windio::Numbers;
using windio::Quote;
using windio::RequireList;
using windio::RequireMap;
using windio::String;

constexpr double kPi = 3.14159265358979323846;
// Grid ends this close to 0 or 1 are taken as 0 or 1 (rounding in files).
constexpr double kGridEndTolerance = 1e-9;
// Input sizes beyond any real blade's (the reference files are 0.15-0.26
// MB, their grids at most a few hundred points, their airfoils 400). The
// file size bounds time and memory before parsing (docs/blades.md, "Checks"):
// a 2e6-point airfoil, 55 MB of text, loads in about 2 s and 370 MB; 1e6
// points in 17 digits take 44 MB. Span grids stay far below: each point
// costs the loft, not just the reader.
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;
constexpr size_t kMaxGridPoints = 10000;
constexpr size_t kMaxAirfoilPoints = 2000000;
// Nodes of the YAML tree (numbers, strings, lists, maps): the airfoil cap's
// 4e6 numbers and room for the rest. It bounds the tree's memory (about 20
// bytes a node beyond the text) and the parse's time when the text is
// dense: 64 MiB of one-digit numbers is 3.4e7 nodes.
constexpr size_t kMaxYamlNodes = 5000000;

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A span grid: in [0, 1], strictly increasing, from 0 (root) to 1 (tip).
// windIO allows repeated points for steps in structural quantities; in an
// outer shape a step would make the surface discontinuous, and no reference
// blade has one, so they are rejected here.
void CheckGrid(std::vector<double>& g,
               const std::function<std::string(size_t)>& field) {
  for (size_t i = 0; i < g.size(); ++i) {
    if (g[i] < 0.0 || g[i] > 1.0) {
      throw InputError(field(i), Num(g[i]) + " outside [0, 1]");
    }
    if (i > 0 && !(g[i] > g[i - 1])) {
      throw InputError(field(i), "grid not strictly increasing (" + Num(g[i]) +
                                     " after " + Num(g[i - 1]) + ")");
    }
  }
  if (g.front() > kGridEndTolerance) {
    throw InputError(field(0),
                     "must start at the root, 0 (got " + Num(g.front()) + ")");
  }
  if (g.back() < 1.0 - kGridEndTolerance) {
    throw InputError(field(g.size() - 1),
                     "must end at the tip, 1 (got " + Num(g.back()) + ")");
  }
  g.front() = 0.0;
  g.back() = 1.0;
}

SpanCurve ReadCurve(const yaml::Node& parent, const std::string& key,
                    const std::string& parent_field) {
  const std::string f = Join(parent_field, key);
  const yaml::Node node = Child(parent, key, parent_field);
  SpanCurve c;
  c.grid = Numbers(Child(node, "grid", f), f + ".grid", kMaxGridPoints);
  c.values = Numbers(Child(node, "values", f), f + ".values", kMaxGridPoints);
  if (c.grid.size() < 2) {
    throw InputError(f + ".grid", std::to_string(c.grid.size()) +
                                      " points, a grid needs at least 2");
  }
  if (c.values.size() != c.grid.size()) {
    throw InputError(f + ".values", std::to_string(c.values.size()) +
                                        " values for a grid of " +
                                        std::to_string(c.grid.size()));
  }
  CheckGrid(c.grid, [&](size_t i) { return Index(f + ".grid", i); });
  return c;
}

// Values within (lo, hi]; `what` says what they are.
void CheckRange(const SpanCurve& c, const std::string& field, double lo,
                double hi, const std::string& what) {
  for (size_t i = 0; i < c.values.size(); ++i) {
    const double v = c.values[i];
    if (!(v > lo && v <= hi)) {
      throw InputError(Index(field + ".values", i), what + ", got " + Num(v));
    }
  }
}

// Twist beyond a quarter turn is no blade's: in a file that states radians
// it is the usual slip of writing degrees.
void CheckTwist(const SpanCurve& c, const std::string& field, double limit,
                const std::string& unit_note) {
  for (size_t i = 0; i < c.values.size(); ++i) {
    if (std::abs(c.values[i]) > limit) {
      throw InputError(
          Index(field + ".values", i),
          "|twist| = " + Num(std::abs(c.values[i])) + " " + unit_note);
    }
  }
}

// The reference axis as a chord fraction from the leading edge: a blade's
// axis lies within its chord. Outside it the sections sit beside the axis,
// and solves on such a blade end at their iteration limit.
void CheckPitchAxis(const SpanCurve& p,
                    const std::function<std::string(size_t)>& field) {
  for (size_t i = 0; i < p.values.size(); ++i) {
    if (!(p.values[i] >= 0.0 && p.values[i] <= 1.0)) {
      throw InputError(field(i), "pitch axis " + Num(p.values[i]) +
                                     " outside [0, 1] (a chord fraction "
                                     "from the leading edge)");
    }
  }
}

// Monotone piecewise-cubic (PCHIP, Fritsch-Carlson) value at s, the
// interpolant windIO prescribes for its distributed quantities.
double Pchip(const SpanCurve& c, double s) {
  const std::vector<double>& g = c.grid;
  const std::vector<double>& v = c.values;
  const size_t n = g.size();
  auto h = [&](size_t i) { return g[i + 1] - g[i]; };
  auto d = [&](size_t i) { return (v[i + 1] - v[i]) / h(i); };
  auto slope = [&](size_t i) -> double {
    if (n == 2) return d(0);
    if (i == 0 || i == n - 1) {
      const size_t a = i == 0 ? 0 : n - 2, b = i == 0 ? 1 : n - 3;
      double m = ((2 * h(a) + h(b)) * d(a) - h(a) * d(b)) / (h(a) + h(b));
      if (m * d(a) <= 0) return 0.0;
      if (d(a) * d(b) <= 0 && std::abs(m) > 3 * std::abs(d(a))) m = 3 * d(a);
      return m;
    }
    if (d(i - 1) * d(i) <= 0) return 0.0;
    const double w1 = 2 * h(i) + h(i - 1), w2 = h(i) + 2 * h(i - 1);
    return (w1 + w2) / (w1 / d(i - 1) + w2 / d(i));
  };
  size_t k = std::upper_bound(g.begin(), g.end(), s) - g.begin();
  k = std::min(std::max<size_t>(k, 1), n - 1) - 1;
  const double t = (s - g[k]) / h(k), t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * v[k] + (t3 - 2 * t2 + t) * h(k) * slope(k) +
         (-2 * t3 + 3 * t2) * v[k + 1] + (t3 - t2) * h(k) * slope(k + 1);
}

// windIO 2's section_offset_y is the distance in metres along the chord line
// from the reference axis to the leading edge (positive: leading edge
// upstream of the axis), so the axis lies section_offset_y / chord aft of
// the leading edge as a chord fraction, which is 1.x's pitch_axis. On the
// union of the two grids, each PCHIP-interpolated.
SpanCurve OffsetOverChord(const SpanCurve& offset, const SpanCurve& chord) {
  SpanCurve p;
  std::merge(offset.grid.begin(), offset.grid.end(), chord.grid.begin(),
             chord.grid.end(), std::back_inserter(p.grid));
  p.grid.erase(std::unique(p.grid.begin(), p.grid.end()), p.grid.end());
  for (double s : p.grid)
    p.values.push_back(Pchip(offset, s) / Pchip(chord, s));
  return p;
}

// Reads the library entries the blade names, in order of first use, each
// checked and oriented. `labels[k]` was read at `label_fields[k]`.
std::vector<AirfoilShape> ReadAirfoils(
    const yaml::Node& root, const std::vector<std::string>& labels,
    const std::vector<std::string>& label_fields,
    const std::string& thickness_key) {
  const yaml::Node lib = Child(root, "airfoils", "");
  RequireList(lib, "airfoils", "airfoils");
  std::map<std::string, size_t> by_name;
  for (size_t i = 0; i < lib.size(); ++i) {
    const std::string f = Index("airfoils", i);
    const std::string name = String(Child(lib[i], "name", f), f + ".name");
    if (!by_name.emplace(name, i).second) {
      throw InputError(f + ".name", "a second airfoil named " + Quote(name) +
                                        " (first at " +
                                        Index("airfoils", by_name[name]) + ")");
    }
  }
  std::vector<AirfoilShape> used;
  for (size_t k = 0; k < labels.size(); ++k) {
    const std::string& name = labels[k];
    if (std::any_of(used.begin(), used.end(),
                    [&](const AirfoilShape& a) { return a.name == name; })) {
      continue;
    }
    const auto it = by_name.find(name);
    if (it == by_name.end()) {
      throw InputError(label_fields[k],
                       "no airfoil named " + Quote(name) + " in airfoils");
    }
    const std::string f = Index("airfoils", it->second);
    const yaml::Node entry = lib[it->second];
    AirfoilShape a;
    a.name = name;
    const std::string tf = Join(f, thickness_key);
    a.relative_thickness = Number(Child(entry, thickness_key, f), tf);
    if (!(a.relative_thickness > 0.0 && a.relative_thickness <= 1.0)) {
      throw InputError(tf, "relative thickness must be in (0, 1], got " +
                               Num(a.relative_thickness));
    }
    const std::string cf = f + ".coordinates";
    const yaml::Node coords = Child(entry, "coordinates", f);
    a.x = Numbers(Child(coords, "x", cf), cf + ".x", kMaxAirfoilPoints);
    a.y = Numbers(Child(coords, "y", cf), cf + ".y", kMaxAirfoilPoints);
    CheckAndOrientAirfoil(a, cf);
    used.push_back(std::move(a));
  }
  return used;
}

void ReadReferenceAxis(const yaml::Node& parent, const std::string& field,
                       BladeOuterShape& b) {
  const std::string f = Join(field, "reference_axis");
  const yaml::Node axis = Child(parent, "reference_axis", field);
  b.ref_x = ReadCurve(axis, "x", f);
  b.ref_y = ReadCurve(axis, "y", f);
  b.ref_z = ReadCurve(axis, "z", f);
}

void ReadVersion1(const yaml::Node& root, const yaml::Node& blade,
                  BladeOuterShape& b) {
  const std::string f = "components.blade.outer_shape_bem";
  const yaml::Node shape = Child(blade, "outer_shape_bem", "components.blade");
  const std::string pf = f + ".airfoil_position";
  const yaml::Node position = Child(shape, "airfoil_position", f);
  b.airfoil_span =
      Numbers(Child(position, "grid", pf), pf + ".grid", kMaxGridPoints);
  const yaml::Node labels = Child(position, "labels", pf);
  RequireList(labels, pf + ".labels", "airfoil names");
  std::vector<std::string> label_fields;
  for (size_t i = 0; i < labels.size(); ++i) {
    label_fields.push_back(Index(pf + ".labels", i));
    b.airfoil_names.push_back(String(labels[i], label_fields.back()));
  }
  if (b.airfoil_span.size() < 2) {
    throw InputError(pf + ".grid", std::to_string(b.airfoil_span.size()) +
                                       " points, a grid needs at least 2");
  }
  if (b.airfoil_names.size() != b.airfoil_span.size()) {
    throw InputError(pf + ".labels", std::to_string(b.airfoil_names.size()) +
                                         " labels for a grid of " +
                                         std::to_string(b.airfoil_span.size()));
  }
  CheckGrid(b.airfoil_span, [&](size_t i) { return Index(pf + ".grid", i); });

  b.chord = ReadCurve(shape, "chord", f);
  CheckRange(b.chord, f + ".chord", 0.0, HUGE_VAL, "chord must be positive");
  b.twist = ReadCurve(shape, "twist", f);
  CheckTwist(b.twist, f + ".twist", kPi / 2,
             "exceeds pi/2: windIO 1.x gives twist in radians, these values "
             "look like degrees");
  b.pitch_axis = ReadCurve(shape, "pitch_axis", f);
  CheckPitchAxis(b.pitch_axis,
                 [&](size_t i) { return Index(f + ".pitch_axis.values", i); });
  if (Has(shape, "rthick")) {
    b.rthick = ReadCurve(shape, "rthick", f);
    CheckRange(b.rthick, f + ".rthick", 0.0, 1.0,
               "relative thickness must be in (0, 1]");
  }
  ReadReferenceAxis(shape, f, b);
  b.airfoils =
      ReadAirfoils(root, b.airfoil_names, label_fields, "relative_thickness");
}

void ReadVersion2(const yaml::Node& root, const yaml::Node& blade,
                  BladeOuterShape& b) {
  const std::string f = "components.blade.outer_shape";
  const yaml::Node shape = Child(blade, "outer_shape", "components.blade");
  const std::string af = f + ".airfoils";
  const yaml::Node list = Child(shape, "airfoils", f);
  RequireList(list, af, "airfoil entries");
  if (list.size() > kMaxGridPoints) {
    throw InputError(af, std::to_string(list.size()) + " entries, more than " +
                             std::to_string(kMaxGridPoints));
  }
  std::vector<std::string> name_fields;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string ef = Index(af, i);
    name_fields.push_back(ef + ".name");
    b.airfoil_names.push_back(String(Child(list[i], "name", ef), ef + ".name"));
    b.airfoil_span.push_back(Number(Child(list[i], "spanwise_position", ef),
                                    ef + ".spanwise_position"));
  }
  if (b.airfoil_span.size() < 2) {
    throw InputError(af, std::to_string(b.airfoil_span.size()) +
                             " entries, the span needs at least 2");
  }
  CheckGrid(b.airfoil_span,
            [&](size_t i) { return Index(af, i) + ".spanwise_position"; });

  b.chord = ReadCurve(shape, "chord", f);
  CheckRange(b.chord, f + ".chord", 0.0, HUGE_VAL, "chord must be positive");
  b.twist = ReadCurve(shape, "twist", f);
  CheckTwist(b.twist, f + ".twist", 90.0,
             "exceeds 90 degrees (windIO 2.x gives twist in degrees)");
  for (double& v : b.twist.values) v *= kPi / 180.0;
  const SpanCurve offset = ReadCurve(shape, "section_offset_y", f);
  b.pitch_axis = OffsetOverChord(offset, b.chord);
  CheckPitchAxis(b.pitch_axis, [&](size_t i) {
    return f + ".section_offset_y (at span " + Num(b.pitch_axis.grid[i]) +
           ", over the chord)";
  });
  if (Has(shape, "section_offset_x")) {
    b.normal_offset =
        OffsetOverChord(ReadCurve(shape, "section_offset_x", f), b.chord);
  }
  b.rthick = ReadCurve(shape, "rthick", f);
  CheckRange(b.rthick, f + ".rthick", 0.0, 1.0,
             "relative thickness must be in (0, 1]");
  ReadReferenceAxis(blade, "components.blade", b);
  b.airfoils = ReadAirfoils(root, b.airfoil_names, name_fields, "rthick");
}

int Version(const yaml::Node& root, const yaml::Node& blade) {
  if (Has(root, "windIO_version")) {
    const std::string v = String(root["windIO_version"], "windIO_version");
    const std::string major = v.substr(0, v.find('.'));
    if (major == "1" || major == "2") return major == "1" ? 1 : 2;
    throw InputError("windIO_version", "unsupported version " + Quote(v) +
                                           " (expected 1.x or 2.x)");
  }
  if (Has(blade, "outer_shape_bem")) return 1;
  if (Has(blade, "outer_shape")) return 2;
  throw InputError("components.blade",
                   "has neither outer_shape_bem (windIO 1.x) nor outer_shape "
                   "(windIO 2.x)");
}

BladeOuterShape FromRoot(const yaml::Node& root, const std::string& source) {
  const yaml::Node blade =
      Child(Child(root, "components", ""), "blade", "components");
  RequireMap(blade, "components.blade");
  BladeOuterShape b;
  b.source = source;
  b.windio_major = Version(root, blade);
  if (b.windio_major == 1) {
    ReadVersion1(root, blade, b);
  } else {
    ReadVersion2(root, blade, b);
  }
  return b;
}

std::string Where(const std::string& source, size_t line) {
  return line == 0 ? source : source + ":" + std::to_string(line);
}

}  // namespace

BladeOuterShape ParseWindioBlade(const std::string& text,
                                 const std::string& source) {
  const std::string where = Printable(source);
  yaml::Tree tree;
  try {
    // A top level that is not a map is the file's first fault, even when
    // the text after it is malformed.
    tree = yaml::Tree::Parse(text, kMaxYamlNodes, [](const yaml::Node& root) {
      RequireMap(root, "");
    });
  } catch (const yaml::SyntaxError& e) {
    throw InputError(Where(where, e.line()),
                     "YAML syntax error: " + Printable(e.what()));
  } catch (const yaml::NodeLimitError& e) {
    throw InputError(
        Where(where, e.line()),
        Printable(e.what()) + ", the most a windIO blade file may have");
  } catch (const InputError& e) {
    throw InputError(where, Printable(e.what()));
  }
  try {
    return FromRoot(tree.Root(), source);
  } catch (const InputError& e) {  // the field's fault, in the file
    throw InputError(where, Printable(e.what()));
  }
}

BladeOuterShape ReadWindioBlade(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string name = Printable(path);
  if (fs::is_directory(path, ec)) {
    throw InputError(name, "is a directory, not a windIO file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name, "cannot open");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    throw InputError(name, std::to_string(size) + " bytes, more than the " +
                               std::to_string(kMaxFileBytes) +
                               " a windIO blade file may have");
  }
  // One read into a string of the file's size, not a stream's copies.
  std::string text;
  if (!ec) text.resize(static_cast<size_t>(size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (in.peek() != std::char_traits<char>::eof()) {  // size unknown or grown
    std::stringstream rest;
    rest << in.rdbuf();
    text += rest.str();
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(name, "empty file");
  }
  return ParseWindioBlade(text, path);
}

}  // namespace bladepath
