# One GoogleTest executable per *_test.cc below tests/ (its folders mirror
# the source folders), all registered with ctest.
include(GoogleTest)
# Labels (ctest -L / -LE): `heavy` marks the executables that repeat whole
# solves over example sets (the conformance suite, the regression baseline,
# the time-limit checks); `long` marks the sweeps, *_long_test.cc, whose
# size the environment variable BLADEPATH_LONG_SAMPLE bounds
# (tests/test_util.h); `unit` marks the rest. BLADEPATH_SKIP_HEAVY_TESTS
# leaves the heavy executables out of a build (the sanitizer stage of .ci/run).
option(BLADEPATH_SKIP_HEAVY_TESTS "Do not build the heavy test executables" OFF)
set(BLADEPATH_HEAVY_TESTS solver_conformance_test regression_test reliability_test)
file(GLOB_RECURSE BLADEPATH_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER BLADEPATH_TEST_SOURCES EXCLUDE REGEX "/tests/(fuzz|install)/")
# The files tests write (testing::TempDir()) stay inside the build tree.
set(BLADEPATH_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${BLADEPATH_TEST_TMPDIR})
# BLADEPATH_PCH precompiles tests/pch.h (gtest, Eigen, nlohmann-json and the
# standard headers) once, in bladepath_test_pch, and every test executable
# reuses it. A reused header needs the same compile flags, so that target gets
# the same libraries and definitions as a test. Clang leaves the timestamp out
# of the header so that ccache (sloppiness pch_defines,time_macros, set by
# scripts/setup.sh) can cache the objects that use it.
option(BLADEPATH_PCH "Precompile the headers the tests share" ON)
# The source tree's and the program's paths (tests/test_paths.h), compiled
# once: the test objects themselves do not depend on where the tree is.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cc CONTENT
"#include \"tests/test_paths.h\"
namespace bladepath::testing {
const char* SourceDir() { return \"${PROJECT_SOURCE_DIR}\"; }
const char* CliPath() { return \"$<TARGET_FILE:bladepath>\"; }
}  // namespace bladepath::testing
")
add_library(bladepath_test_paths STATIC ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cc)
target_include_directories(bladepath_test_paths PRIVATE ${PROJECT_SOURCE_DIR})
function(bladepath_test_target name)
  target_link_libraries(${name} PRIVATE bladepath_compare bladepath_test_paths
    GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  if(BLADEPATH_PCH)
    target_compile_options(${name} PRIVATE
      "$<$<CXX_COMPILER_ID:Clang>:SHELL:-Xclang -fno-pch-timestamp>")
    if(name STREQUAL "bladepath_test_pch")
      target_precompile_headers(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pch.h)
    else()
      target_precompile_headers(${name} REUSE_FROM bladepath_test_pch)
    endif()
  endif()
endfunction()
if(BLADEPATH_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pch_owner.cc
    CONTENT "// Compiles tests/pch.h for the test executables.\n")
  add_executable(bladepath_test_pch ${CMAKE_CURRENT_BINARY_DIR}/pch_owner.cc)
  bladepath_test_target(bladepath_test_pch)
endif()

foreach(src ${BLADEPATH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  set(labels unit)
  if(name IN_LIST BLADEPATH_HEAVY_TESTS)
    if(BLADEPATH_SKIP_HEAVY_TESTS)
      continue()
    endif()
    set(labels heavy)
  elseif(name MATCHES "_long_test$")
    set(labels long)
  endif()
  add_executable(${name} ${src})
  bladepath_test_target(${name})
  add_dependencies(${name} bladepath)
  # Time-limit tests measure wall time: keep other tests off the cores.
  if(name STREQUAL "reliability_test")
    set(serial RUN_SERIAL TRUE)
  else()
    set(serial)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 LABELS "${labels}" ${serial}
      ENVIRONMENT "TEST_TMPDIR=${BLADEPATH_TEST_TMPDIR}")
endforeach()

# find_package(bladepath) from an installed tree.
add_test(NAME install_consumer
  COMMAND ${PROJECT_SOURCE_DIR}/tests/install/check.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
