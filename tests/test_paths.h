#pragma once

// Where the tests find the source tree and the command-line program. The
// paths live in one generated source (tests/CMakeLists.txt) rather than in
// every test's compile flags, so that a test's object does not depend on
// where the tree is checked out and a compiler cache can share it between
// clones.
namespace bladepath::testing {
const char* SourceDir();
const char* CliPath();
}  // namespace bladepath::testing

#define BLADEPATH_SOURCE_DIR ::bladepath::testing::SourceDir()
#define BLADEPATH_CLI ::bladepath::testing::CliPath()
