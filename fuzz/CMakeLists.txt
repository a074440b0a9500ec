# libFuzzer targets for harmex's readers (make fuzz, scripts/run-fuzz). Built only with
# -DHARMEX_FUZZ=ON and clang (the top-level CMakeLists.txt checks the compiler and gives every
# translation unit -fsanitize=fuzzer-no-link,address,undefined). Each target feeds its input
# to one reader and catches harmex::Error only: anything else escaping, a crash, a sanitizer
# report, a hang (-timeout) or an allocation past -rss_limit_mb is a bug in the reader.
add_custom_target(harmex_fuzz)

function(harmex_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} harmex_options)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(harmex_fuzz ${name})
endfunction()

# The world reader is compiled in from src/io rather than linked as harmex_io, which would
# pull every module above sim (field, plan, explore, sources: most of the fuzz build's time)
# into a build that fuzzes none of them.
harmex_fuzz_target(fuzz_world_yaml harmex_sim yaml-cpp)
target_sources(fuzz_world_yaml PRIVATE ${PROJECT_SOURCE_DIR}/src/io/world_file.cpp
                                       ${PROJECT_SOURCE_DIR}/src/io/world_writer.cpp)
target_include_directories(fuzz_world_yaml PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
harmex_fuzz_target(fuzz_octomap harmex_map)
harmex_fuzz_target(fuzz_scan_graph harmex_map)
harmex_fuzz_target(fuzz_mesh harmex_sim)
harmex_fuzz_target(fuzz_euroc_calib harmex_sense)
harmex_fuzz_target(fuzz_tum harmex_sense)
harmex_fuzz_target(fuzz_stereo harmex_sense)
