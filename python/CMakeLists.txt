# The `harmex` Python module: pybind11 bindings of the library (python/*.cpp) as the
# extension harmex._harmex, in a package folder with python/harmex/__init__.py:
# build/python/harmex/, so PYTHONPATH=build/python makes `import harmex` work from the
# build tree. The static libraries it links are built with POSITION_INDEPENDENT_CODE.
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation or stripping (the libraries are not built for LTO,
# and a link with it takes minutes here); pybind11 still hides the module's symbols.
pybind11_add_module(harmex_python MODULE NO_EXTRAS ${_sources})
set_target_properties(harmex_python PROPERTIES
  OUTPUT_NAME _harmex
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/harmex)
target_include_directories(harmex_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(harmex_python PRIVATE harmex::harmex harmex_options)

# The package's pure-Python part, next to the extension.
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/harmex/*.py)
foreach(_py ${_py_files})
  get_filename_component(_name ${_py} NAME)
  configure_file(${_py} ${PROJECT_BINARY_DIR}/python/harmex/${_name} COPYONLY)
endforeach()

# Installed into the interpreter's site folder under the prefix (Debian's python3 reads
# PREFIX/lib/python3.X/dist-packages for /usr and /usr/local alike).
set(HARMEX_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where the harmex Python package installs, relative to the prefix")
install(TARGETS harmex_python LIBRARY DESTINATION ${HARMEX_PYTHON_INSTALL_DIR}/harmex)
install(FILES ${_py_files} DESTINATION ${HARMEX_PYTHON_INSTALL_DIR}/harmex)
