// The windIO reader on faults of the file itself (empty, binary, a
// directory) and on sizes beyond any blade's: each is refused naming the
// file, in printable text, before a large input is parsed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "problems/blade/windio.h"
#include "problems/types.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

using testing::Data;
using testing::ReadText;
using testing::Replace;
using testing::WriteTemp;

// Faults of the file itself, and sizes beyond any blade's: each names the
// file, in printable text, before any parsing of a large input.
TEST(Windio, FileFaultsNameTheFile) {
  const std::string minimal = ReadText(Data("tests/data/windio_minimal.yaml"));
  std::string grid = "[0.0";
  std::string values = "[3";
  for (int i = 1; i <= 10000; ++i) {
    grid += ", " + std::to_string(i / 10000.0);
    values += ", 3";
  }
  std::string airfoil_x = "[1";
  for (int i = 1; i <= 2000000; ++i) airfoil_x += ", 0.5";
  struct FileFault {
    std::string name, text, message;
  };
  const std::vector<FileFault> faults = {
      {"empty", "", "empty file"},
      {"binary", std::string("\x01\x02\xff\xfe: [\x80\x00", 8),
       "YAML syntax error"},
      {"chord_grid_too_long",
       Replace(minimal,
               "chord:\n        grid: [0.0, 0.25, 0.5, 0.75, 1.0]\n        "
               "values: [3, 3.6, 3, 2, 1]",
               "chord:\n        grid: " + grid +
                   "]\n        values: " + values + "]"),
       "components.blade.outer_shape_bem.chord.grid: 10001 values, more than "
       "10000"},
      {"airfoil_too_long",
       Replace(minimal,
               "x: [1, 0.93301, 0.75, 0.5, 0.25, 0.066987, 0, 0.066987, 0.25, "
               "0.5, 0.75, 0.93301, 1]",
               "x: " + airfoil_x + "]"),
       "airfoils[0].coordinates.x: 2000001 values, more than 2000000"},
      {"too_large", minimal, "67108865 bytes, more than the 67108864"},
  };
  for (const FileFault& f : faults) {
    const std::string path = WriteTemp("file_" + f.name, f.text);
    // Past the cap by one byte of trailing NULs: a sparse file, no 64 MiB
    // written.
    if (f.name == "too_large")
      std::filesystem::resize_file(path, 64u << 20 | 1);
    try {
      ReadWindioBlade(path);
      ADD_FAILURE() << f.name << ": no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ":", 0), 0u) << f.name << ": " << what;
      EXPECT_NE(what.find(f.message), std::string::npos)
          << f.name << ": " << what;
      for (char c : what) {
        EXPECT_TRUE(c >= 0x20 && c < 0x7f) << f.name << ": " << what;
      }
    }
  }
  try {
    ReadWindioBlade(::testing::TempDir());
    ADD_FAILURE() << "a directory loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bladepath
