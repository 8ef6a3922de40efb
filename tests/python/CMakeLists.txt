# The Python module (pymodule/) under /usr/bin/python3: only when the extension is built.
if(NOT TARGET arches_python)
  return()
endif()
add_test(NAME python.module
         COMMAND ${ARCHES_PYTHON} -m unittest -v test_module
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.module PROPERTIES TIMEOUT 300
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;ARCHES_GENERATOR=$<TARGET_FILE:arches-generator>;ARCHES_ANALYZER=$<TARGET_FILE:arches-analyzer>")
if(TARGET arches-store)
  set_tests_properties(python.module PROPERTIES FIXTURES_REQUIRED figures_small_db)
  set_property(TEST python.module APPEND PROPERTY ENVIRONMENT "ARCHES_SMALL_DATA=${CMAKE_BINARY_DIR}/tests/figures/small")
endif()
