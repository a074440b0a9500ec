find_package(benchmark REQUIRED)
# One benchmark program per file: bench/<name>.cpp -> harmex_bench_<name>.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(harmex_bench_${_name} ${_src})
  target_compile_definitions(harmex_bench_${_name} PRIVATE
    HARMEX_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    HARMEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(harmex_bench_${_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(harmex_bench_${_name} PRIVATE harmex::harmex benchmark::benchmark
                                                      harmex_options)
  set_target_properties(harmex_bench_${_name} PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
