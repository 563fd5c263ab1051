# Experiments on relaxations of thin elliptic cones (README.md), built
# against an installed bladepath (cmake --install BUILD --prefix PREFIX).
cmake_minimum_required(VERSION 3.22)
project(cone_relaxations CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(bladepath REQUIRED)
foreach(name secant_cuts sector_branch_bound virtual_solid)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE bladepath::solvers)
endforeach()
