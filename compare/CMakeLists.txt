# Comparison runner, tables and figures. Sources: every .cc here except
# benchmarks (bench_*.cc), which become their own executables.
file(GLOB BLADEPATH_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER BLADEPATH_COMPARE_SOURCES EXCLUDE REGEX "/bench_[^/]*\\.cc$")
add_library(bladepath_compare ${BLADEPATH_COMPARE_SOURCES})
add_library(bladepath::compare ALIAS bladepath_compare)
set_target_properties(bladepath_compare PROPERTIES EXPORT_NAME compare)
target_link_libraries(bladepath_compare PUBLIC bladepath_solvers)
# The suites, and the apps and tests above them, read problem files of every
# solid type. The whole archive keeps the object that registers windio_blade
# (problems/blade/blade_solid_type.cc), which nothing references by name.
target_link_libraries(bladepath_compare PUBLIC
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,bladepath_blade>")
install(TARGETS bladepath_compare EXPORT bladepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(BLADEPATH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB BLADEPATH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
  foreach(src ${BLADEPATH_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE bladepath_compare benchmark::benchmark)
    target_compile_definitions(${name} PRIVATE BLADEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
