// The YAML layer under the windIO reader (problems/blade/yaml_tree.h):
// anchors and aliases, merge keys refused, yaml-cpp's nulls and number
// spellings, only the first document, syntax errors with their line.
#include <gtest/gtest.h>

#include <string>

#include "problems/blade/windio.h"
#include "problems/blade/yaml_tree.h"
#include "problems/types.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

using testing::Data;
using testing::ReadText;
using testing::Replace;

const char kChord[] = "values: [3, 3.6, 3, 2, 1]";

std::string Minimal() {
  return ReadText(Data("tests/data/windio_minimal.yaml"));
}

// The message of ParseWindioBlade on `text`, or "" when it loads.
std::string Error(const std::string& text) {
  try {
    ParseWindioBlade(text, "t.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WindioYaml, AliasIsTheAnchoredNode) {
  const std::string text = Replace(
      Replace(Minimal(), "twist:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.0]",
              "twist:\n        grid: &g [0.0, 0.25, 0.5, 0.75, 1.0]"),
      "pitch_axis:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.0]",
      "pitch_axis:\n        grid: *g");
  const BladeOuterShape a = ParseWindioBlade(Minimal(), "a");
  const BladeOuterShape b = ParseWindioBlade(text, "b");
  EXPECT_EQ(a.pitch_axis.grid, b.pitch_axis.grid);
  EXPECT_EQ(a.pitch_axis.values, b.pitch_axis.values);
  EXPECT_EQ(Error(Replace(Minimal(), kChord, "values: *nowhere")),
            "t.yaml:12: YAML syntax error: the alias *nowhere names no "
            "anchor defined before it");
}

TEST(WindioYaml, MergeKeyIsRefused) {
  const std::string text = Replace(
      Minimal(), "      chord:\n",
      "      base: &b {grid: [0.0, 1.0]}\n      chord:\n        <<: *b\n");
  EXPECT_EQ(Error(text),
            "t.yaml:12: YAML syntax error: merge keys (<<) are not supported");
  // Quoted, it is an ordinary key.
  EXPECT_EQ(Error(Replace(text, "<<:", "'<<':")), "");
}

// Numbers and nulls read as yaml-cpp 0.7 read them (each case checked
// against its convert<double>).
TEST(WindioYaml, ScalarsReadAsBefore) {
  const std::string field =
      "t.yaml: components.blade.outer_shape_bem.chord.values";
  struct Case {
    const char* values;
    const char* error;  // "" when it loads
  } const cases[] = {
      {"[+3, '3.6', \"3 \", 2e0, 1.]", ""},
      {"[+.5, 00.5, \"1.5\\t\", 1e+5, 1.5e-3]", ""},
      {"[3, 0x10, 3, 2, 1]", "[1]: expected a number, got '0x10'"},
      {"[3, 1e, 3, 2, 1]", "[1]: expected a number, got '1e'"},
      {"[3, 1_000, 3, 2, 1]", "[1]: expected a number, got '1_000'"},
      {"[3, .NaN, 3, 2, 1]", "[1]: must be finite, got '.NaN'"},
      {"[3, -.5, 3, 2, 1]", "[1]: chord must be positive, got -0.5"},
      {"[3, 1e400, 3, 2, 1]", "[1]: expected a number, got '1e400'"},
      {"[3, 1e-400, 3, 2, 1]", "[1]: chord must be positive, got 0"},
      {"[3, inf, 3, 2, 1]", "[1]: expected a number, got 'inf'"},
      {"[3, .Inf, 3, 2, 1]", "[1]: must be finite, got '.Inf'"},
      {"[3, ' 3', 3, 2, 1]", "[1]: expected a number, got ' 3'"},
      {"[3, +-3, 3, 2, 1]", "[1]: expected a number, got '+-3'"},
      {"[3, ~, 3, 2, 1]", "[1]: expected a number, got null"},
      {"[3, NULL, 3, 2, 1]", "[1]: expected a number, got null"},
      {"[3, '~', 3, 2, 1]", "[1]: expected a number, got '~'"},
      {"[3, [1], 3, 2, 1]", "[1]: expected a number, got a list"},
      {"Null", ": expected a list of numbers, got null"},
      {"'null'", ": expected a list of numbers, got the scalar 'null'"},
  };
  for (const Case& c : cases) {
    const std::string what =
        Error(Replace(Minimal(), kChord, std::string("values: ") + c.values));
    EXPECT_EQ(what, *c.error ? field + c.error : "") << c.values;
  }
  const BladeOuterShape b = ParseWindioBlade(
      Replace(Minimal(), kChord, "values: [+3, '3.6', \"3 \", 2e0, 1.]"), "t");
  EXPECT_EQ(b.chord.values, (std::vector<double>{3, 3.6, 3, 2, 1}));
  const BladeOuterShape c =
      ParseWindioBlade(Replace(Minimal(), kChord,
                               "values: [+.5, 00.5, \"1.5\\t\", 1e+5, 1.5e-3]"),
                       "t");
  EXPECT_EQ(c.chord.values, (std::vector<double>{0.5, 0.5, 1.5, 1e5, 1.5e-3}));
}

TEST(WindioYaml, OnlyTheFirstDocument) {
  EXPECT_EQ(Error(Minimal() + "---\n[unclosed\n"), "");
  EXPECT_EQ(Error("---\n- a\n---\n" + Minimal()),
            "t.yaml: (top level): expected a map, got a list");
  EXPECT_EQ(Error("# only a comment\n"),
            "t.yaml: (top level): expected a map, got null");
}

TEST(WindioYaml, SyntaxErrorHasItsLine) {
  EXPECT_EQ(Error(Replace(Minimal(), kChord, "values: [3, 3.6, 3, 2, 1")),
            "t.yaml:13: YAML syntax error: while parsing a flow sequence, did "
            "not find expected ',' or ']'");
  // Bytes that are not UTF-8: the reader's error, at the line of the byte.
  EXPECT_EQ(Error(Replace(Minimal(), "name: thin", "name: th\xff")),
            "t.yaml:43: YAML syntax error: invalid leading UTF-8 octet");
}

TEST(WindioYaml, TreeLookups) {
  const yaml::Tree t =
      yaml::Tree::Parse("a: 1\nb: [x, {c: 2}]\na: 3\n? [k]\n: v\n");
  const yaml::Node root = t.Root();
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root.size(), 4u);
  EXPECT_EQ(root["a"].Scalar(), "1");  // the first of repeated keys
  EXPECT_EQ(root["b"].size(), 2u);
  EXPECT_EQ(root["b"][1]["c"].Scalar(), "2");
  EXPECT_FALSE(root["b"][2].IsDefined());
  EXPECT_FALSE(root["z"].IsDefined());
  EXPECT_FALSE(root["a"]["x"].IsDefined());
  EXPECT_EQ(root["b"][0].c_str(), std::string("x"));
}

// The node cap counts every node and alias, and names the line it is
// passed on.
TEST(WindioYaml, NodeLimit) {
  const std::string text = "a: &x [1, 2]\nb: *x\n";  // 6 nodes, 1 alias
  EXPECT_NO_THROW(yaml::Tree::Parse(text, 7));
  try {
    yaml::Tree::Parse(text, 6);
    ADD_FAILURE() << "no error";
  } catch (const yaml::NodeLimitError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_STREQ(e.what(),
                 "more than 6 YAML nodes (numbers, strings, lists, maps)");
  }
}

}  // namespace
}  // namespace bladepath
