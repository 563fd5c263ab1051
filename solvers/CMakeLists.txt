# Backends: every .cc here and in search/, ipopt/, ceres/ and constraints/,
# plus the registry.
file(GLOB BLADEPATH_SOLVER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/search/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/ceres/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/constraints/*.cc)
add_library(bladepath_solvers ${BLADEPATH_SOLVER_SOURCES})
add_library(bladepath::solvers ALIAS bladepath_solvers)
set_target_properties(bladepath_solvers PROPERTIES EXPORT_NAME solvers)
target_link_libraries(bladepath_solvers PUBLIC bladepath_problems bladepath_nn_sa
  PRIVATE PkgConfig::IPOPT Ceres::ceres)
install(TARGETS bladepath_solvers EXPORT bladepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bladepath/solvers
  FILES_MATCHING PATTERN "*.h")

# The revision this build came from, regenerated at every build.
add_custom_target(bladepath_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.h
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.h)
add_dependencies(bladepath_solvers bladepath_git_revision)
target_include_directories(bladepath_solvers PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated
  ${CHOLMOD_INCLUDE_DIR})
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
target_link_libraries(bladepath_solvers PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
