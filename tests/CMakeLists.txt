find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module: tests/<module>/*.cpp -> harmex_test_<module>.
#
# The tests that explore a world to completion (or run the CLI's loop) carry the ctest label
# `slow`, so `ctest -LE slow` is the inner loop; `make test` runs everything. Per module, a
# gtest filter (':'-separated patterns) names them.
set(HARMEX_SLOW_TESTS_explore "Explorer.*Complete*:Explorer.SameSeedSameResult:Explorer.FrontierNoPoseCanClearEndsUnreachable:Explorer.TwoDimensionalModeStaysInThePlane")
set(HARMEX_SLOW_TESTS_plan "*.ExploresSmallWorldsToCompletion:*.CompletesASmallRoomWithTheExplorer")
set(HARMEX_SLOW_TESTS_apps "CliExplore.*:ExploreSensor.Stereo*:ExploreSensor.Vo*")
set(HARMEX_SLOW_TESTS_sources "VoStereoSource.TracksAgainAfterAGapOfBlankFrames")
set(HARMEX_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH
    "The shared real data (octomap, middlebury, euroc)")
file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_test_dirs})
  if(IS_DIRECTORY ${_dir})
    get_filename_component(_module ${_dir} NAME)
    file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*.cpp)
    if(_sources)
      add_executable(harmex_test_${_module} ${_sources})
      target_include_directories(harmex_test_${_module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                                 ${PROJECT_SOURCE_DIR}/src)
      target_compile_definitions(harmex_test_${_module} PRIVATE
        HARMEX_SHARED_DATA_DIR="${HARMEX_SHARED_DATA_DIR}"
        HARMEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        HARMEX_BINARY_DIR="${PROJECT_BINARY_DIR}")
      # A module's tests link only that module (and what it depends on), so each module
      # builds and tests on its own; tests/apps run the CLI and link everything.
      # The planner and loop tests explore simulated worlds: they link the sources too.
      if(_module STREQUAL "plan" OR _module STREQUAL "explore")
        set(_lib harmex_${_module} harmex_sources)
      elseif(TARGET harmex_${_module})
        set(_lib harmex_${_module})
      else()
        set(_lib harmex::harmex)
      endif()
      target_link_libraries(harmex_test_${_module} PRIVATE ${_lib} GTest::gtest GTest::gtest_main
                                                           harmex_options)
      if(DEFINED HARMEX_SLOW_TESTS_${_module})
        # Two discoveries split the program's tests by a gtest filter: the slow ones carry
        # the label.
        gtest_discover_tests(harmex_test_${_module} WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                             TEST_FILTER "-${HARMEX_SLOW_TESTS_${_module}}"
                             DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
        gtest_discover_tests(harmex_test_${_module} WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                             TEST_FILTER "${HARMEX_SLOW_TESTS_${_module}}"
                             DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS slow)
      else()
        gtest_discover_tests(harmex_test_${_module} WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                             DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
      endif()
    endif()
  endif()
endforeach()

# The CLI's parts that need no subcommand around them (the bench's command lines, the
# process pool) are compiled into the CLI tests as well, which call them directly.
target_sources(harmex_test_apps PRIVATE ${PROJECT_SOURCE_DIR}/apps/harmex/bench_command_line.cpp
                                        ${PROJECT_SOURCE_DIR}/apps/harmex/process_pool.cpp)
target_include_directories(harmex_test_apps PRIVATE ${PROJECT_SOURCE_DIR}/apps/harmex)

# The fuzz targets' inputs (fuzz/corpus and tests/data/fuzz_regressions) replayed through the
# same code the libFuzzer targets run: fuzz/<target>.hpp, header-only, so GCC builds it too.
target_include_directories(harmex_test_io PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)

# The plot scripts' self-test: `harmex explore` and a small `harmex bench` on tiny worlds,
# their folders through scripts/plot_run.py and plot_bench.py, with checks on the PNGs.
# Debian's python3 (python3-matplotlib, numpy).
add_test(NAME plot_scripts_selftest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plots/selftest_plots.py
                 $<TARGET_FILE:harmex_cli> ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(plot_scripts_selftest PROPERTIES TIMEOUT 300 LABELS slow)

# The run view (`harmex view`) in a real browser: headless Chromium (Debian's chromium,
# SwiftShader's WebGL) driven over the DevTools protocol on real runs of tiny_room: no console
# error, a canvas that is drawn, #scan=K, both paths of an overlay; then the size and load
# time of paper_room's page, printed. python3's standard library only.
add_test(NAME view_browser_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/view/view_browser_test.py
                 $<TARGET_FILE:harmex_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(view_browser_test PROPERTIES TIMEOUT 600 LABELS slow)

# The Python module's tests (tests/python, pytest) and the notebook-style example on the tiny
# world, with Debian's python3 and the module from the build tree (python/CMakeLists.txt;
# not built under HARMEX_SANITIZE). HARMEX_CLI is the CLI the tests compare runs with.
if(TARGET harmex_python)
  set(_python_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "HARMEX_CLI=$<TARGET_FILE:harmex_cli>"
    "HARMEX_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "HARMEX_SHARED_DATA_DIR=${HARMEX_SHARED_DATA_DIR}"
    "PYTHONDONTWRITEBYTECODE=1")
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/python -q
                   -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${_python_env}" TIMEOUT 300)
  add_test(NAME python_example
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/explore_in_python.py
                   --world ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_room.yaml
                   --out ${PROJECT_BINARY_DIR}/python_example
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_example PROPERTIES ENVIRONMENT "${_python_env}" TIMEOUT 300)
endif()

# The soak (issue #19, scripts/soak.py; `make soak` runs the whole matrix): generated worlds
# of every kind explored by every planner, 2D and 3D, each run checked against the true
# world by harmex_soak_check (tests/soak/checker). The slice here: maze and hall, every
# planner, 2D and 3D, one seed, one 1-vs-2-thread pair.
add_executable(harmex_soak_check ${CMAKE_CURRENT_SOURCE_DIR}/soak/checker/soak_check.cpp)
target_link_libraries(harmex_soak_check PRIVATE harmex::harmex harmex_options)
set_target_properties(harmex_soak_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                   ${PROJECT_BINARY_DIR}/bin)
add_test(NAME soak_slice
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/soak.py --slice --jobs 2
                 --harmex $<TARGET_FILE:harmex_cli> --checker $<TARGET_FILE:harmex_soak_check>
                 --out ${PROJECT_BINARY_DIR}/soak-slice)
set_tests_properties(soak_slice PROPERTIES TIMEOUT 300 LABELS soak)
