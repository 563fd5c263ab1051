# libFuzzer targets (clang only): configure with -DBLADEPATH_FUZZ=ON.
foreach(name problem_fuzz options_fuzz windio_fuzz)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# Problem files may name any solid type: the whole blade archive registers
# windio_blade (problems/blade/blade_solid_type.cc).
target_link_libraries(problem_fuzz PRIVATE bladepath_solvers
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,bladepath_blade>")
target_link_libraries(options_fuzz PRIVATE bladepath_solvers
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,bladepath_blade>")
target_link_libraries(windio_fuzz PRIVATE bladepath_blade)
