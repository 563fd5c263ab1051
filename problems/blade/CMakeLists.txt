# Real blades (docs/blades.md): the windIO reader, airfoils, the lofted surface
# as a face, the windio_blade solid type and the paper's regions and parts.
# Sources: every .cc in this folder.
file(GLOB BLADEPATH_BLADE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(bladepath_blade ${BLADEPATH_BLADE_SOURCES})
add_library(bladepath::blade ALIAS bladepath_blade)
set_target_properties(bladepath_blade PROPERTIES EXPORT_NAME blade)
target_link_libraries(bladepath_blade PUBLIC bladepath_problems)
# libyaml (Debian 12's libyaml-dev 0.2.5), through yaml_tree.cc alone;
# windio.h does not expose it.
target_link_libraries(bladepath_blade PRIVATE PkgConfig::YAML)
install(TARGETS bladepath_blade EXPORT bladepathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bladepath/problems/blade
  FILES_MATCHING PATTERN "*.h")
