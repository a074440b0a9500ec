find_package(benchmark REQUIRED)
# One benchmark program per file: bench/<name>.cpp -> harmex_bench_<name>.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(harmex_bench_${_name} ${_src})
  target_compile_definitions(harmex_bench_${_name} PRIVATE
    HARMEX_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    HARMEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(harmex_bench_${_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(harmex_bench_${_name} PRIVATE harmex::harmex benchmark::benchmark
                                                      harmex_options)
  set_target_properties(harmex_bench_${_name} PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()

# hypre's BoomerAMG, the solver bench's outside anchor (bench/hypre_boomeramg.hpp), for that
# program only. Debian's libhypre-dev ships no CMake config or pkg-config file, only headers
# in include/hypre and libHYPRE.so, built with MPI (whose headers HYPRE.h includes); the C
# API is all it needs (MPI_CXX_SKIP_MPICXX keeps MPI's C++ bindings out of the headers).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
target_include_directories(harmex_bench_solvers SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
target_link_libraries(harmex_bench_solvers PRIVATE ${HYPRE_LIBRARY} MPI::MPI_CXX)
