add_library(bladepath_problems
  json_fields.cc face.cc solid.cc solid_boundary.cc solids.cc problem.cc metrics.cc solver.cc result_io.cc robot.cc robot_metrics.cc
  blade/part_fit.cc blade/windio.cc blade/windio_airfoil.cc blade/airfoil_nose.cc
  blade/airfoil_blend.cc blade/blade_interp.cc blade/blade_surface.cc
  blade/blade_surface_plane.cc blade/blade_loft.cc blade/blade_loft_nearest.cc
  blade/blade_loft_grid.cc blade/blade_solid.cc blade/blade_regions.cc
  blade/blade_curvature.cc blade/airfoil_knots.cc)
add_library(bladepath::problems ALIAS bladepath_problems)
set_target_properties(bladepath_problems PROPERTIES EXPORT_NAME problems)
target_include_directories(bladepath_problems PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bladepath>)
target_link_libraries(bladepath_problems PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Debian 12's yaml-cpp 0.7 exports the plain target `yaml-cpp` (0.8 adds
# yaml-cpp::yaml-cpp); windio.h does not expose it.
target_link_libraries(bladepath_problems PRIVATE yaml-cpp)
install(TARGETS bladepath_problems EXPORT bladepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bladepath/problems
  FILES_MATCHING PATTERN "*.h")
# Lower bounds and certificates (docs/certify.md): part of the shared layer,
# like the metrics, so that Solver::Solve bounds every result; they use
# problems/ only.
file(GLOB BLADEPATH_CERTIFY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/certify/*.cc)
target_sources(bladepath_problems PRIVATE ${BLADEPATH_CERTIFY_SOURCES})
