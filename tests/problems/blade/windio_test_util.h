#pragma once
// File helpers of the windIO tests: the repository's data, a file's text,
// one-substitution variants of a minimal blade written to temporary files.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "problems/blade/windio.h"
#include "problems/types.h"
#include "tests/test_paths.h"

namespace bladepath::testing {

inline std::string Data(const std::string& name) {
  return std::string(BLADEPATH_SOURCE_DIR) + "/" + name;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with the first `from` replaced by `to`; fails the test if `from`
// is not there (a battery entry that no longer applies).
inline std::string Replace(std::string text, const std::string& from,
                           const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the minimal file: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// `text` written to a temporary .yaml file named after `name`.
inline std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "windio_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// ReadWindioBlade(path) fails with one line that starts with the file's name
// and holds `needle`.
inline void ExpectReadError(const std::string& path,
                            const std::string& needle) {
  try {
    ReadWindioBlade(path);
    ADD_FAILURE() << path << ": no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace bladepath::testing
