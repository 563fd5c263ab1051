// The precompiled header of every test executable (tests/CMakeLists.txt,
// option BLADEPATH_PCH): the third-party and standard headers most tests
// include, parsed once per build instead of once per test. Project headers
// stay out, so that editing one rebuilds only the tests that include it.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
