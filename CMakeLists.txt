cmake_minimum_required(VERSION 3.25)
project(harmex VERSION 0.1.0 DESCRIPTION "Harmonic-function 3D exploration with stereo"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HARMEX_WERROR "Treat warnings as errors" OFF)
option(HARMEX_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(HARMEX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HARMEX_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HARMEX_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see scripts/run-fuzz)" OFF)
# HARMEX_BUILD_PYTHON (the `harmex` Python module, python/) is declared below, once pybind11
# has been looked for: on by default where it is found.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- Dependencies: all from Debian packages (scripts/install-deps) -------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(embree 3 REQUIRED)
find_package(Ceres REQUIRED)

# octomap 1.9 exports imported targets without include directories; give them one.
if(TARGET octomap AND NOT TARGET harmex_octomap)
  add_library(harmex_octomap INTERFACE)
  target_include_directories(harmex_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(harmex_octomap INTERFACE ${OCTOMAP_LIBRARIES})
  install(TARGETS harmex_octomap EXPORT harmexTargets)
endif()

# COIN-OR Cbc and Clp (the offline oracle's set cover), by pkg-config: an interface target
# like harmex_octomap's, so that the exported package needs no finder of its own.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED cbc)
if(NOT TARGET harmex_cbc)
  add_library(harmex_cbc INTERFACE)
  target_include_directories(harmex_cbc SYSTEM INTERFACE ${CBC_INCLUDE_DIRS})
  target_link_libraries(harmex_cbc INTERFACE ${CBC_LINK_LIBRARIES})
  install(TARGETS harmex_cbc EXPORT harmexTargets)
endif()

# --- Common flags ----------------------------------------------------------------------
add_library(harmex_options INTERFACE)
target_compile_options(harmex_options INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic>)
if(HARMEX_WERROR)
  target_compile_options(harmex_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
if(HARMEX_SANITIZE)
  target_compile_options(harmex_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined>)
  target_link_options(harmex_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined>)
endif()
install(TARGETS harmex_options EXPORT harmexTargets)

# The fuzz build (make fuzz, scripts/run-fuzz): every translation unit carries libFuzzer's
# coverage instrumentation and ASan + UBSan, so the readers in the library are what is
# explored; the fuzz targets themselves link libFuzzer's main (fuzz/CMakeLists.txt).
if(HARMEX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HARMEX_FUZZ=ON needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}): configure a separate "
                        "build with -DCMAKE_CXX_COMPILER=clang++-16 (Debian: clang-16 "
                        "libclang-rt-16-dev libomp-16-dev), as scripts/run-fuzz does")
  endif()
  if(HARMEX_SANITIZE)
    message(FATAL_ERROR "HARMEX_FUZZ=ON already builds with ASan and UBSan: leave HARMEX_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- The library: one static library per stage of the loop; the arrows point one way ----
# core <- map <- field <- plan (streamline, A*, the planners) <- explore (the loop);
# core <- sim, core <- sense;  sources (depth from sim and sense) above explore;  io and the
# CLI on top;  oracle (the offline bound on a known world) uses sim and plan's grid moves.
function(harmex_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT _sources)
    # A module with no sources yet is header-only.
    add_library(harmex_${name} INTERFACE)
    set(_public INTERFACE)
  else()
    add_library(harmex_${name} STATIC ${_sources})
    set(_public PUBLIC)
    set_target_properties(harmex_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_include_directories(harmex_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(harmex_${name} PRIVATE harmex_options)
  endif()
  add_library(harmex::${name} ALIAS harmex_${name})
  set_target_properties(harmex_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(harmex_${name}
    ${_public} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(harmex_${name} ${_public} ${ARG_DEPS})
  install(TARGETS harmex_${name} EXPORT harmexTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

harmex_module(core DEPS Eigen3::Eigen)
harmex_module(map DEPS harmex_core harmex_octomap)
harmex_module(field DEPS harmex_map OpenMP::OpenMP_CXX)
harmex_module(plan DEPS harmex_field)
harmex_module(sim DEPS harmex_map embree)
harmex_module(sense DEPS harmex_core yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
                         opencv_features2d Ceres::ceres)
harmex_module(explore DEPS harmex_plan harmex_map)
harmex_module(sources DEPS harmex_explore harmex_sim harmex_sense)
harmex_module(io DEPS harmex_sources yaml-cpp nlohmann_json::nlohmann_json)
harmex_module(oracle DEPS harmex_sim harmex_plan harmex_cbc)

# The run view's page (harmex view) inlines three.js and OrbitControls from Debian's
# libjs-three (r111) and its own template and script; all are built into harmex_io.
find_file(HARMEX_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          DOC "three.js r111, minified (Debian: libjs-three)")
find_file(HARMEX_ORBIT_CONTROLS_JS OrbitControls.js
          PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH
          DOC "three.js's OrbitControls, the non-module build (Debian: libjs-three)")
if(NOT HARMEX_THREE_JS OR NOT HARMEX_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (scripts/install-deps), "
                      "or set HARMEX_THREE_JS and HARMEX_ORBIT_CONTROLS_JS")
endif()
set(_view_assets three_js=${HARMEX_THREE_JS} orbit_controls_js=${HARMEX_ORBIT_CONTROLS_JS}
                 view_page_html=${PROJECT_SOURCE_DIR}/src/io/view/view_page.html
                 viewer_js=${PROJECT_SOURCE_DIR}/src/io/view/viewer.js)
set(_view_asset_files ${HARMEX_THREE_JS} ${HARMEX_ORBIT_CONTROLS_JS}
                      ${PROJECT_SOURCE_DIR}/src/io/view/view_page.html
                      ${PROJECT_SOURCE_DIR}/src/io/view/viewer.js)
set(_view_assets_cpp ${PROJECT_BINARY_DIR}/generated/view_assets.cpp)
add_custom_command(
  OUTPUT ${_view_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_view_assets_cpp} -DHEADER=io/view_assets.hpp
          -DNAMESPACE=harmex::io::detail "-DASSETS=${_view_assets}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${_view_asset_files} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the run view's page assets"
  VERBATIM)
target_sources(harmex_io PRIVATE ${_view_assets_cpp})
# Shipped worlds, presets and scripts by name (io/data_dirs.hpp): the source tree's, or the
# installed copy.
target_compile_definitions(harmex_io PRIVATE
  HARMEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HARMEX_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/harmex")

add_library(harmex INTERFACE)
add_library(harmex::harmex ALIAS harmex)
target_link_libraries(harmex INTERFACE harmex_core harmex_map harmex_field harmex_plan
                                       harmex_sim harmex_sense harmex_explore harmex_sources
                                       harmex_io harmex_oracle)
install(TARGETS harmex EXPORT harmexTargets)
install(DIRECTORY include/harmex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# --- The command-line tool ----------------------------------------------------------------
file(GLOB HARMEX_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/harmex/*.cpp)
add_executable(harmex_cli ${HARMEX_APP_SOURCES})
set_target_properties(harmex_cli PROPERTIES OUTPUT_NAME harmex
                                            RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(harmex_cli PRIVATE harmex::harmex CLI11::CLI11 harmex_options)
install(TARGETS harmex_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY worlds DESTINATION ${CMAKE_INSTALL_DATADIR}/harmex)
# geb079.yaml reads ../data/octomap/geb079.bt
install(DIRECTORY data/octomap DESTINATION ${CMAKE_INSTALL_DATADIR}/harmex/data)
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/harmex)
install(DIRECTORY scripts DESTINATION ${CMAKE_INSTALL_DATADIR}/harmex USE_SOURCE_PERMISSIONS)

# --- Exported CMake package: find_package(harmex) ---------------------------------------
install(EXPORT harmexTargets NAMESPACE harmex:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/harmex)
configure_package_config_file(cmake/harmexConfig.cmake.in
  ${PROJECT_BINARY_DIR}/harmexConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/harmex)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/harmexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/harmexConfig.cmake ${PROJECT_BINARY_DIR}/harmexConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/harmex)

# --- The Python module: `import harmex` (python/) ----------------------------------------
# Debian's interpreter by default (python3-numpy and python3-pytest are its packages; a
# python3 earlier on PATH may not see them). Not in the sanitizer build: an ASan-built
# extension only imports into a python3 with libasan preloaded, so that build leaves the
# module and its tests out.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the harmex module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development)
set(_pybind11_found OFF)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(_pybind11_found ON)
  endif()
endif()
option(HARMEX_BUILD_PYTHON "Build the harmex Python module (pybind11)" ${_pybind11_found})
if(HARMEX_BUILD_PYTHON AND HARMEX_SANITIZE)
  message(STATUS "harmex: HARMEX_SANITIZE is on: the Python module and its tests are left out")
elseif(HARMEX_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "HARMEX_BUILD_PYTHON needs pybind11 and Python 3 (Debian: pybind11-dev "
                        "python3-dev, scripts/install-deps)")
  endif()
  add_subdirectory(python)
endif()

# --- Tests and benchmarks ----------------------------------------------------------------------
if(HARMEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HARMEX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HARMEX_FUZZ)
  add_subdirectory(fuzz)
endif()
