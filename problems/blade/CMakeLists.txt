# Real blades (docs/blades.md): the windIO reader, airfoils, the lofted surface
# as a face, the windio_blade solid type and the paper's regions and parts.
# Sources: every .cc in this folder.
file(GLOB BLADEPATH_BLADE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(bladepath_blade ${BLADEPATH_BLADE_SOURCES})
add_library(bladepath::blade ALIAS bladepath_blade)
set_target_properties(bladepath_blade PROPERTIES EXPORT_NAME blade)
target_link_libraries(bladepath_blade PUBLIC bladepath_problems)
# Debian 12's yaml-cpp 0.7 exports the plain target `yaml-cpp` (0.8 adds
# yaml-cpp::yaml-cpp); windio.h does not expose it.
target_link_libraries(bladepath_blade PRIVATE yaml-cpp)
install(TARGETS bladepath_blade EXPORT bladepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bladepath/problems/blade
  FILES_MATCHING PATTERN "*.h")
