cmake_minimum_required(VERSION 3.24)  # $<LINK_LIBRARY:WHOLE_ARCHIVE>
project(bladepath VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(BLADEPATH_BUILD_TESTS "Build the tests" ON)
option(BLADEPATH_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(BLADEPATH_FUZZ "Build the libFuzzer targets (clang)" OFF)
set(BLADEPATH_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

add_compile_options(-Wall -Wextra -Wpedantic)
if(BLADEPATH_SANITIZE)
  add_compile_options(-fsanitize=${BLADEPATH_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${BLADEPATH_SANITIZE})
endif()

if(BLADEPATH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)

include(GNUInstallDirs)
add_subdirectory(problems)
add_subdirectory(nn_sa)
add_subdirectory(solvers)
add_subdirectory(compare)
add_subdirectory(apps)

if(BLADEPATH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(BLADEPATH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Exported package: find_package(bladepath) gives bladepath::problems etc.
include(CMakePackageConfigHelpers)
install(EXPORT bladepathTargets NAMESPACE bladepath::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bladepath)
configure_package_config_file(cmake/bladepathConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bladepathConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bladepath)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/bladepathConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bladepathConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bladepathConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bladepath)
install(FILES problems/root.json problems/middle.json problems/tip.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bladepath/problems)
