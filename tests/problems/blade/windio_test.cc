// The windIO reader on the reference blades (facts from their reports and
// from the files) and on faulty variants of a minimal synthetic blade.
#include "problems/blade/windio.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "problems/types.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

using testing::Data;
using testing::ReadText;
using testing::Replace;
using testing::WriteTemp;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string Blade(const std::string& name) {
  return Data("problems/blades/windio/" + name);
}

double SignedArea(const AirfoilShape& a) {
  double area = 0.0;
  for (size_t i = 0; i < a.x.size(); ++i) {
    const size_t j = (i + 1) % a.x.size();
    area += 0.5 * (a.x[i] * a.y[j] - a.x[j] * a.y[i]);
  }
  return area;
}

// Span at which a curve is largest, and its value there.
std::pair<double, double> Max(const SpanCurve& c) {
  const size_t i =
      std::max_element(c.values.begin(), c.values.end()) - c.values.begin();
  return {c.grid[i], c.values[i]};
}

void ExpectWellFormed(const BladeOuterShape& b) {
  ASSERT_EQ(b.airfoil_names.size(), b.airfoil_span.size());
  for (const std::string& name : b.airfoil_names) {
    EXPECT_TRUE(
        std::any_of(b.airfoils.begin(), b.airfoils.end(),
                    [&](const AirfoilShape& a) { return a.name == name; }))
        << name;
  }
  for (const AirfoilShape& a : b.airfoils) {
    ASSERT_EQ(a.x.size(), a.y.size()) << a.name;
    // Trailing edge, suction side first: counter-clockwise.
    EXPECT_GT(SignedArea(a), 0.0) << a.name;
    EXPECT_GE(a.x.front(), 0.999) << a.name;
    EXPECT_GE(a.x.back(), 0.999) << a.name;
  }
  for (const SpanCurve* c :
       {&b.chord, &b.twist, &b.pitch_axis, &b.ref_x, &b.ref_y, &b.ref_z}) {
    ASSERT_EQ(c->grid.size(), c->values.size());
    EXPECT_EQ(c->grid.front(), 0.0);
    EXPECT_EQ(c->grid.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(c->grid.begin(), c->grid.end()));
  }
}

// Numbers stated by the issue and the turbine's report (Gaertner et al.
// 2020): 117 m blade, 5.2 m root chord, maximum chord 5.77 m at s ~ 0.2,
// twist 15.6 deg at the root to -2.2 deg, prebend -4 m at the tip.
void ExpectIea15(const BladeOuterShape& b) {
  ExpectWellFormed(b);
  EXPECT_NEAR(b.ref_z.values.back(), 117.0, 1e-9);
  EXPECT_NEAR(b.ref_x.values.back(), -4.0, 1e-9);
  EXPECT_NEAR(b.chord.values.front(), 5.2, 1e-12);
  const auto [s_max, chord_max] = Max(b.chord);
  EXPECT_NEAR(chord_max, 5.77, 0.01);
  EXPECT_NEAR(s_max, 0.20, 0.02);
  EXPECT_NEAR(b.twist.values.front() / kDeg, 15.6, 0.05);
  const double twist_min =
      *std::min_element(b.twist.values.begin(), b.twist.values.end());
  EXPECT_NEAR(twist_min / kDeg, -2.2, 0.05);
  EXPECT_EQ(b.airfoils.size(), 8u);  // circular + 7 FFA-W3 sections
  EXPECT_EQ(b.airfoil_names.front(), "circular");
  EXPECT_EQ(b.airfoil_names.back(), "FFA-W3-211");
}

TEST(Windio, Iea15Version1) {
  const BladeOuterShape b =
      ReadWindioBlade(Blade("IEA-15-240-RWT.windIO1.yaml"));
  EXPECT_EQ(b.windio_major, 1);
  ExpectIea15(b);
}

TEST(Windio, Iea15Version2) {
  const BladeOuterShape b =
      ReadWindioBlade(Blade("IEA-15-240-RWT.windIO2.yaml"));
  EXPECT_EQ(b.windio_major, 2);
  ExpectIea15(b);
}

// The two IEA-15 files describe one blade: after the unit conversions
// (degrees, section_offset_y / chord) chord, twist and pitch axis agree to
// rounding, 1e-12, where both files have a grid point (the 1.x pitch-axis
// grid is a subset of 2.0's).
TEST(Windio, Iea15VersionsAgree) {
  const BladeOuterShape v1 =
      ReadWindioBlade(Blade("IEA-15-240-RWT.windIO1.yaml"));
  const BladeOuterShape v2 =
      ReadWindioBlade(Blade("IEA-15-240-RWT.windIO2.yaml"));
  auto expect_same = [](const SpanCurve& a, const SpanCurve& b,
                        const char* what) {
    int common = 0;
    for (size_t i = 0; i < a.grid.size(); ++i) {
      for (size_t j = 0; j < b.grid.size(); ++j) {
        if (std::abs(a.grid[i] - b.grid[j]) > 1e-12) continue;
        ++common;
        EXPECT_NEAR(a.values[i], b.values[j], 1e-12)
            << what << " at " << a.grid[i];
      }
    }
    EXPECT_EQ(common, static_cast<int>(std::min(a.grid.size(), b.grid.size())))
        << what;
  };
  expect_same(v1.chord, v2.chord, "chord");
  expect_same(v1.twist, v2.twist, "twist");
  expect_same(v1.pitch_axis, v2.pitch_axis, "pitch_axis");
  expect_same(v1.ref_x, v2.ref_x, "prebend");
  ASSERT_EQ(v1.airfoils.size(), v2.airfoils.size());
  for (size_t k = 0; k < v1.airfoils.size(); ++k) {
    EXPECT_EQ(v1.airfoils[k].name, v2.airfoils[k].name);
    EXPECT_EQ(v1.airfoils[k].relative_thickness,
              v2.airfoils[k].relative_thickness);
    EXPECT_EQ(v1.airfoils[k].x, v2.airfoils[k].x);
    EXPECT_EQ(v1.airfoils[k].y, v2.airfoils[k].y);
  }
}

// Bortolotti et al. 2019: 63 m blade, 2.6 m root chord, maximum chord 4.3 m,
// 2.5 m prebend; its flatback FX77 sections start on the pressure side.
TEST(Windio, Iea34Version1) {
  const BladeOuterShape b =
      ReadWindioBlade(Blade("IEA-3.4-130-RWT.windIO1.yaml"));
  EXPECT_EQ(b.windio_major, 1);
  ExpectWellFormed(b);
  EXPECT_NEAR(b.ref_z.values.back(), 63.0, 1e-9);
  EXPECT_NEAR(b.ref_x.values.back(), -2.5, 1e-9);
  EXPECT_NEAR(b.chord.values.front(), 2.6, 1e-12);
  EXPECT_NEAR(Max(b.chord).second, 4.30, 0.01);
  EXPECT_NEAR(b.twist.values.front() / kDeg, 20.0, 0.01);
  EXPECT_EQ(b.airfoils.size(), 7u);
  EXPECT_TRUE(b.rthick.grid.empty());
}

// The 2.x minimal blade is the 1.x one written the 2.x way (twist to 5
// significant digits in degrees, so to 1e-5 rad).
TEST(Windio, MinimalVersionsAgree) {
  const BladeOuterShape v1 =
      ReadWindioBlade(Data("tests/data/windio_minimal.yaml"));
  const BladeOuterShape v2 =
      ReadWindioBlade(Data("tests/data/windio_minimal2.yaml"));
  ExpectWellFormed(v1);
  ExpectWellFormed(v2);
  EXPECT_EQ(v1.chord.values, v2.chord.values);
  ASSERT_EQ(v1.twist.values.size(), v2.twist.values.size());
  for (size_t i = 0; i < v1.twist.values.size(); ++i) {
    EXPECT_NEAR(v1.twist.values[i], v2.twist.values[i], 1e-5);
    EXPECT_NEAR(v1.pitch_axis.values[i], v2.pitch_axis.values[i], 1e-12);
  }
  EXPECT_EQ(v1.rthick.values, v2.rthick.values);
  EXPECT_EQ(v1.airfoil_span, v2.airfoil_span);
  EXPECT_EQ(v1.airfoil_names, v2.airfoil_names);
}

// An airfoil given from the trailing edge over the pressure side first is
// put in the suction-side-first order, the same as the original.
TEST(Windio, ReversedAirfoilIsReordered) {
  const std::string text = ReadText(Data("tests/data/windio_minimal.yaml"));
  const BladeOuterShape ref = ParseWindioBlade(text, "minimal");
  const AirfoilShape& thin = ref.airfoils[2];
  auto list = [](std::vector<double> v) {
    std::reverse(v.begin(), v.end());
    std::ostringstream s;
    s.precision(17);
    for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "[") << v[i];
    return s.str() + "]";
  };
  std::ostringstream original_x, original_y;
  const size_t at = text.find("name: thin");
  ASSERT_NE(at, std::string::npos);
  const size_t x0 = text.find("x: [", at), x1 = text.find('\n', x0);
  const size_t y0 = text.find("y: [", at), y1 = text.find('\n', y0);
  std::string reversed = text;
  reversed.replace(y0, y1 - y0, "y: " + list(thin.y));
  reversed.replace(x0, x1 - x0, "x: " + list(thin.x));
  const BladeOuterShape b = ParseWindioBlade(reversed, "reversed");
  ASSERT_EQ(b.airfoils[2].x.size(), thin.x.size());
  for (size_t i = 0; i < thin.x.size(); ++i) {
    EXPECT_NEAR(b.airfoils[2].x[i], thin.x[i], 1e-15);
    EXPECT_NEAR(b.airfoils[2].y[i], thin.y[i], 1e-15);
  }
}

// 2.x section offsets on a grid of their own: the pitch axis comes on the
// union of the offset and chord grids, exactly offset / chord where both
// have a point.
TEST(Windio, OffsetOnItsOwnGrid) {
  const std::string text =
      Replace(ReadText(Data("tests/data/windio_minimal2.yaml")),
              "section_offset_y:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.0]\n"
              "        values: [1.5, 1.44, 0.9, 0.6, 0.3]",
              "section_offset_y:\n        grid: [0.0, 0.5, 1.0]\n"
              "        values: [1.5, 0.9, 0.3]");
  const BladeOuterShape b = ParseWindioBlade(text, "offset grid");
  ASSERT_EQ(b.pitch_axis.grid.size(), 5u);  // chord's grid contains it
  EXPECT_EQ(b.pitch_axis.grid, b.chord.grid);
  EXPECT_NEAR(b.pitch_axis.values[0], 1.5 / 3.0, 1e-15);
  EXPECT_NEAR(b.pitch_axis.values[2], 0.9 / 3.0, 1e-15);
  EXPECT_NEAR(b.pitch_axis.values[4], 0.3 / 1.0, 1e-15);
  // Between offset points: PCHIP through (0, 1.5), (0.5, 0.9), (1, 0.3) is
  // the straight line (equal slopes), 1.2 at s = 0.25, over chord 3.6.
  EXPECT_NEAR(b.pitch_axis.values[1], 1.2 / 3.6, 1e-15);
}

struct Fault {
  const char* name;
  int version;         // which minimal file it edits
  const char* from;    // text replaced...
  const char* to;      // ...by this
  const char* prefix;  // the message starts with this
};

const Fault kFaults[] = {
    {"missing_chord", 1,
     "      chord:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.0]\n        values: "
     "[3, 3.6, 3, 2, 1]\n",
     "", "components.blade.outer_shape_bem.chord: missing key"},
    {"chord_length", 1, "values: [3, 3.6, 3, 2, 1]", "values: [3, 3.6]",
     "components.blade.outer_shape_bem.chord.values: 2 values for a grid of 5"},
    {"twist_not_monotone", 1, "twist:\n        grid: [0.0, 0.25, 0.5,",
     "twist:\n        grid: [0.0, 0.5, 0.25,",
     "components.blade.outer_shape_bem.twist.grid[2]: grid not strictly "
     "increasing"},
    {"repeated_grid_point", 1, "pitch_axis:\n        grid: [0.0, 0.25, 0.5,",
     "pitch_axis:\n        grid: [0.0, 0.25, 0.25,",
     "components.blade.outer_shape_bem.pitch_axis.grid[2]: grid not strictly "
     "increasing"},
    {"grid_outside", 1,
     "pitch_axis:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.0]",
     "pitch_axis:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.2]",
     "components.blade.outer_shape_bem.pitch_axis.grid[4]: 1.2 outside [0, 1]"},
    {"grid_short_of_tip", 1, "z:\n          grid: [0.0, 0.25, 0.5, 0.75, 1.0]",
     "z:\n          grid: [0.0, 0.25, 0.5, 0.75, 0.9]",
     "components.blade.outer_shape_bem.reference_axis.z.grid[4]: must end at "
     "the tip"},
    {"chord_nan", 1, "values: [3, 3.6, 3, 2, 1]", "values: [3, .nan, 3, 2, 1]",
     "components.blade.outer_shape_bem.chord.values[1]: must be finite"},
    {"prebend_inf", 1, "values: [0.0, -0.1, -0.3, -0.6, -1.0]",
     "values: [0.0, -0.1, -0.3, -0.6, -.inf]",
     "components.blade.outer_shape_bem.reference_axis.x.values[4]: must be "
     "finite"},
    {"chord_zero", 1, "values: [3, 3.6, 3, 2, 1]", "values: [3, 3.6, 3, 0, 1]",
     "components.blade.outer_shape_bem.chord.values[3]: chord must be "
     "positive"},
    {"chord_not_number", 1, "values: [3, 3.6, 3, 2, 1]",
     "values: [3, abc, 3, 2, 1]",
     "components.blade.outer_shape_bem.chord.values[1]: expected a number, got "
     "'abc'"},
    {"twist_not_list", 1, "values: [0.2, 0.15, 0.05, 0, -0.03]", "values: 0.2",
     "components.blade.outer_shape_bem.twist.values: expected a list of "
     "numbers"},
    {"twist_in_degrees", 1, "values: [0.2, 0.15, 0.05, 0, -0.03]",
     "values: [11.5, 8.6, 2.9, 0, -1.7]",
     "components.blade.outer_shape_bem.twist.values[0]: |twist| = 11.5 exceeds "
     "pi/2"},
    {"unknown_airfoil", 1, "labels: [circle, thick, thin]",
     "labels: [circle, thick, thinn]",
     "components.blade.outer_shape_bem.airfoil_position.labels[2]: no airfoil "
     "named 'thinn'"},
    {"labels_length", 1, "labels: [circle, thick, thin]",
     "labels: [circle, thick]",
     "components.blade.outer_shape_bem.airfoil_position.labels: 2 labels for a "
     "grid of 3"},
    {"missing_ref_y", 1,
     "        y:\n          grid: [0.0, 1.0]\n          values: [0.0, 0.0]\n",
     "", "components.blade.outer_shape_bem.reference_axis.y: missing key"},
    {"rthick_zero", 1, "values: [1.0, 0.4, 0.3, 0.2, 0.18]",
     "values: [1.0, 0.4, 0.3, 0.2, 0]",
     "components.blade.outer_shape_bem.rthick.values[4]: relative thickness "
     "must be in (0, 1]"},
    {"airfoil_xy_length", 1,
     "name: thin\n    coordinates:\n      x: [1, 0.96194, 0.85355, 0.69134, "
     "0.5, 0.30866, 0.14645, 0.03806, 0, 0.03806, 0.14645, 0.30866, 0.5, "
     "0.69134, 0.85355, 0.96194, 1]\n      y: [0, 0.010555",
     "name: thin\n    coordinates:\n      x: [1, 0, 1]\n      y: [0, 0.010555",
     "airfoils[2].coordinates.y: 17 values for 3 x values"},
    {"airfoil_too_few", 1,
     "name: thin\n    coordinates:\n      x: [1, 0.96194, 0.85355, 0.69134, "
     "0.5, 0.30866, 0.14645, 0.03806, 0, 0.03806, 0.14645, 0.30866, 0.5, "
     "0.69134, 0.85355, 0.96194, 1]\n      y: [0, 0.010555, 0.037729, "
     "0.071067, 0.098737, 0.10894, 0.091588, 0.050995, 0, -0.043745, "
     "-0.06766, -0.071026, -0.059848, -0.040498, -0.020586, -0.0056413, 0]",
     "name: thin\n    coordinates:\n      x: [1, 0, 1]\n      y: [0, 0.1, 0]",
     "airfoils[2].coordinates.x: 3 points, an outline needs at least 5"},
    {"airfoil_off_trailing_edge", 1,
     "name: thin\n    coordinates:\n      x: [1,",
     "name: thin\n    coordinates:\n      x: [0.9,",
     "airfoils[2].coordinates.x: must start and end at the trailing edge"},
    {"airfoil_sides_cross", 1, "0.098737", "-0.2",
     "airfoils[2].coordinates: the outline crosses itself"},
    {"airfoil_thickness", 1, "relative_thickness: 0.18",
     "relative_thickness: 1.8",
     "airfoils[2].relative_thickness: relative thickness must be in (0, 1]"},
    {"airfoil_name_twice", 1, "name: thick", "name: circle",
     "airfoils[1].name: a second airfoil named 'circle'"},
    {"no_components", 1,
     "components:", "component:", "components: missing key"},
    {"no_outer_shape", 1, "outer_shape_bem:", "outer_shape_bam:",
     "components.blade: has neither outer_shape_bem"},
    {"top_level_list", 1, "name: minimal test blade",
     "- name: minimal test blade\n- x:\n", "(top level): expected a map"},
    {"unsupported_version", 2, "windIO_version: '2.0'", "windIO_version: '3.0'",
     "windIO_version: unsupported version '3.0'"},
    {"twist_degrees_too_large", 2, "values: [11.459,", "values: [114.59,",
     "components.blade.outer_shape.twist.values[0]: |twist| = 114.59 exceeds "
     "90 degrees"},
    {"spanwise_not_monotone", 2, "spanwise_position: 1.0",
     "spanwise_position: 0.2",
     "components.blade.outer_shape.airfoils[2].spanwise_position: grid not "
     "strictly increasing"},
    {"missing_section_offset", 2, "section_offset_y:", "section_offset_z:",
     "components.blade.outer_shape.section_offset_y: missing key"},
    {"section_offset_x", 2, "      rthick:\n",
     "      section_offset_x:\n        grid: [0.0, 1.0]\n        values: "
     "[0.1]\n      rthick:\n",
     "components.blade.outer_shape.section_offset_x.values: 1 values for a "
     "grid of 2"},
    {"missing_airfoil_rthick", 2, "    rthick: 0.18\n", "",
     "airfoils[2].rthick: missing key"},
    {"no_airfoil_library", 2,
     "\nairfoils:", "\nairfoil_library:", "airfoils: missing key"},
    {"version2_missing_ref_axis", 2, "    reference_axis:", "    ref_axis:",
     "components.blade.reference_axis: missing key"},
    // Issue 24's gaps.
    {"pitch_axis_above_one", 1, "values: [0.5, 0.4, 0.3, 0.3, 0.3]",
     "values: [0.5, 0.4, 1.4, 0.3, 0.3]",
     "components.blade.outer_shape_bem.pitch_axis.values[2]: pitch axis 1.4 "
     "outside [0, 1]"},
    {"pitch_axis_negative", 1, "values: [0.5, 0.4, 0.3, 0.3, 0.3]",
     "values: [-0.2, 0.4, 0.3, 0.3, 0.3]",
     "components.blade.outer_shape_bem.pitch_axis.values[0]: pitch axis -0.2 "
     "outside [0, 1]"},
    {"offset_beyond_chord", 2, "values: [1.5, 1.44, 0.9, 0.6, 0.3]",
     "values: [1.5, 1.44, 4.2, 0.6, 0.3]",
     "components.blade.outer_shape.section_offset_y (at span 0.5, over the "
     "chord): pitch axis 1.4 outside [0, 1]"},
    {"offset_negative", 2, "values: [1.5, 1.44, 0.9, 0.6, 0.3]",
     "values: [1.5, 1.44, 0.9, 0.6, -0.3]",
     "components.blade.outer_shape.section_offset_y (at span 1, over the "
     "chord): pitch axis -0.3 outside [0, 1]"},
    {"binary_label", 1, "labels: [circle, thick, thin]",
     "labels: [circle, thick, \"th\\x01in\\xff\"]",
     "components.blade.outer_shape_bem.airfoil_position.labels[2]: no airfoil "
     "named 'th\\x01in\\xc3\\xbf'"},
    {"airfoil_touches_itself", 1, "0.098737", "-0.059848",
     "airfoils[2].coordinates: the outline touches itself (point 4 is point "
     "12)"},
    {"version2_unknown_airfoil", 2, "- name: thin", "- name: thinn",
     "components.blade.outer_shape.airfoils[2].name: no airfoil named "
     "'thinn'"},
    {"version2_chord_zero", 2, "values: [3, 3.6, 3, 2, 1]",
     "values: [3, 3.6, 0, 2, 1]",
     "components.blade.outer_shape.chord.values[2]: chord must be positive"},
    {"version2_rthick_above_one", 2, "values: [1.0, 0.4, 0.3, 0.2, 0.18]",
     "values: [1.2, 0.4, 0.3, 0.2, 0.18]",
     "components.blade.outer_shape.rthick.values[0]: relative thickness must "
     "be in (0, 1]"},
};

TEST(Windio, FaultsNameTheField) {
  const std::string minimal[] = {
      ReadText(Data("tests/data/windio_minimal.yaml")),
      ReadText(Data("tests/data/windio_minimal2.yaml"))};
  // The unedited files load.
  for (const std::string& text : minimal) {
    EXPECT_NO_THROW(ParseWindioBlade(text, "minimal"));
  }
  int checked = 0;
  for (const Fault& f : kFaults) {
    const std::string path =
        WriteTemp(f.name, Replace(minimal[f.version - 1], f.from, f.to));
    try {
      ReadWindioBlade(path);
      ADD_FAILURE() << f.name << ": no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      // The file, then the field.
      EXPECT_EQ(what.rfind(path + ": " + f.prefix, 0), 0u)
          << f.name << ": " << what;
      for (char c : what) {
        EXPECT_TRUE(c >= 0x20 && c < 0x7f) << f.name << ": " << what;
      }
      EXPECT_EQ(what.find('\n'), std::string::npos) << f.name << ": " << what;
      ++checked;
    }
  }
  EXPECT_GE(checked, 42);
}

// The YAML parser's own errors become one line naming file and line.
TEST(Windio, SyntaxErrorNamesFileAndLine) {
  const std::string text =
      Replace(ReadText(Data("tests/data/windio_minimal.yaml")),
              "labels: [circle, thick, thin]", "labels: [circle, thick, thin");
  const std::string path = WriteTemp("syntax", text);
  testing::ExpectReadError(path, "YAML syntax error");
  EXPECT_THROW(ReadWindioBlade(::testing::TempDir() + "no_such_blade.yaml"),
               InputError);
}

}  // namespace
}  // namespace bladepath
