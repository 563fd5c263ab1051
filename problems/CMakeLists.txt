# The shared layer: faces, solids and the solid-type registry, problem files,
# metrics and the solver interface. Real blades are problems/blade/.
add_library(bladepath_problems
  json_fields.cc face.cc solid.cc solid_boundary.cc solids.cc solid_registry.cc
  problem.cc metrics.cc solver.cc budget.cc result_io.cc robot.cc robot_metrics.cc
  robot_depth.cc parallel.cc)
add_library(bladepath::problems ALIAS bladepath_problems)
set_target_properties(bladepath_problems PROPERTIES EXPORT_NAME problems)
target_include_directories(bladepath_problems PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bladepath>)
target_link_libraries(bladepath_problems PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  Threads::Threads)
install(TARGETS bladepath_problems EXPORT bladepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bladepath/problems
  FILES_MATCHING PATTERN "*.h" PATTERN "blade" EXCLUDE)
# Lower bounds and certificates (docs/certify.md): part of the shared layer,
# like the metrics, so that Solver::Solve bounds every result; they use
# problems/ only.
file(GLOB BLADEPATH_CERTIFY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/certify/*.cc)
target_sources(bladepath_problems PRIVATE ${BLADEPATH_CERTIFY_SOURCES})

add_subdirectory(blade)
