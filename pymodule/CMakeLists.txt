# The Python package `arches` (docs/python.md): arches/__init__.py beside the generated protobuf
# bindings in build/python/arches/, and the compiled extension arches._arches, a thin pybind11
# binding over arches_analyzer and arches_importer. Without pybind11 the package still holds
# arches.v1 and says, when used, that the extension was not built.
set(ARCHES_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/arches)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/arches/__init__.py ${ARCHES_PYTHON_PACKAGE}/__init__.py COPYONLY)

if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (Debian: pybind11-dev): the Python module arches._arches is not built")
  return()
endif()

# The static libraries go into a shared object: position-independent code, without semantic
# interposition so the executables' code keeps the inlining it has without -fPIC.
foreach(lib arches_core arches_proto arches_schema arches_analyzer arches_importer)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endforeach()

pybind11_add_module(arches_python MODULE Module.cpp)
set_target_properties(arches_python PROPERTIES OUTPUT_NAME _arches LIBRARY_OUTPUT_DIRECTORY ${ARCHES_PYTHON_PACKAGE})
target_link_libraries(arches_python PRIVATE arches_analyzer arches_importer arches_warnings)
