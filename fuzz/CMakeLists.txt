# libFuzzer targets for harmex's readers (make fuzz, scripts/run-fuzz). Built only with
# -DHARMEX_FUZZ=ON and clang (the top-level CMakeLists.txt checks the compiler and gives every
# translation unit -fsanitize=fuzzer-no-link,address,undefined). Each target feeds its input
# to one reader (fuzz/<target>.hpp) and takes a harmex::Error as a rejection: anything else
# escaping, a crash, a sanitizer report, a hang (-timeout) or an allocation past -rss_limit_mb
# is a bug in the reader.
#
# The targets link the readers' own sources, not the module libraries: those would build all
# of sense (visual odometry, Ceres bundle adjustment), sim (Embree, the world generator) and,
# through io, every module above sim, none of which a target calls. A reader that comes to
# call into another file shows up here as a link error: add the file.
set(_src ${PROJECT_SOURCE_DIR}/src)
add_library(harmex_fuzz_readers STATIC
  ${_src}/core/camera.cpp
  ${_src}/map/occupancy_map.cpp ${_src}/map/scan_graph.cpp ${_src}/map/dense_grid.cpp
  ${_src}/map/grid_geometry.cpp
  ${_src}/sim/mesh.cpp ${_src}/sim/world_spec.cpp ${_src}/sim/camera_params.cpp
  ${_src}/sense/stereo_matcher.cpp ${_src}/sense/sad5_matcher.cpp
  ${_src}/sense/opencv_matchers.cpp ${_src}/sense/stereo_rectifier.cpp
  ${_src}/sense/stereo_rig.cpp ${_src}/sense/trajectory.cpp
  ${_src}/io/world_file.cpp ${_src}/io/world_writer.cpp)
target_include_directories(harmex_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/include
                                               PRIVATE ${_src} ${_src}/io)
target_link_libraries(harmex_fuzz_readers
  PUBLIC Eigen3::Eigen harmex_octomap yaml-cpp opencv_core opencv_imgproc opencv_calib3d
  PRIVATE harmex_options)

add_custom_target(harmex_fuzz)

function(harmex_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE harmex_fuzz_readers harmex_options)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(harmex_fuzz ${name})
endfunction()

foreach(_target fuzz_world_yaml fuzz_octomap fuzz_scan_graph fuzz_mesh fuzz_euroc_calib fuzz_tum
                fuzz_stereo)
  harmex_fuzz_target(${_target})
endforeach()
