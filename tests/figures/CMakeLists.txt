# The figure pipeline on the small preset's database: scripts/paper-runs.sh --preset small builds it
# (fixture), then figures/plot_paper.py draws from it and test_plot_paper.py checks what was drawn
# against direct SQL. Python, because the plotting tool is (Debian's python3 with matplotlib).
set(ARCHES_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib and numpy (Debian packages)")
set(small_data ${CMAKE_CURRENT_BINARY_DIR}/small)

if(TARGET arches-generator AND TARGET arches-analyzer AND TARGET arches-store)
  add_test(NAME figures.small_database
           COMMAND ${CMAKE_COMMAND} -E env
                   ARCHES_GENERATOR=$<TARGET_FILE:arches-generator>
                   ARCHES_ANALYZER=$<TARGET_FILE:arches-analyzer>
                   ARCHES_STORE=$<TARGET_FILE:arches-store>
                   ${CMAKE_CURRENT_SOURCE_DIR}/make_small_database.sh ${PROJECT_SOURCE_DIR} ${small_data})
  set_tests_properties(figures.small_database PROPERTIES FIXTURES_SETUP figures_small_db TIMEOUT 600)

  add_test(NAME figures.plot_paper
           COMMAND ${ARCHES_PYTHON} -m unittest -v test_plot_paper
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(figures.plot_paper PROPERTIES
                       FIXTURES_REQUIRED figures_small_db TIMEOUT 900
                       ENVIRONMENT "ARCHES_SMALL_DATA=${small_data};PYTHONDONTWRITEBYTECODE=1;ARCHES_GENERATOR=$<TARGET_FILE:arches-generator>;ARCHES_ANALYZER=$<TARGET_FILE:arches-analyzer>;ARCHES_STORE=$<TARGET_FILE:arches-store>")
endif()

# Pure unit tests of the statistics and geometry helpers: no executables needed.
add_test(NAME figures.statistics
         COMMAND ${ARCHES_PYTHON} -m unittest -v test_statistics
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(figures.statistics PROPERTIES TIMEOUT 60 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

# The packing comparison (figures/compare_packings.py): two-sample tests by hand, seeds grouped into
# packings on synthetic runs with a known shift.
add_test(NAME figures.comparison
         COMMAND ${ARCHES_PYTHON} -m unittest -v test_comparison
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(figures.comparison PROPERTIES TIMEOUT 60 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
if(TARGET arches-generator AND TARGET arches-analyzer AND TARGET arches-store)
  set_tests_properties(figures.comparison PROPERTIES FIXTURES_REQUIRED figures_small_db
                       ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;ARCHES_SMALL_DATA=${small_data}")
endif()

# Bond-order crystallinity (scripts/crystallinity.py, reading the analyzer's numbers): rows and
# events by hand, a fresh sequential deposit through the analyzer, and the small store read from SQL
# and through the analyzer, when the executables are built.
add_test(NAME figures.crystallinity
         COMMAND ${ARCHES_PYTHON} -m unittest -v test_crystallinity
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(figures.crystallinity PROPERTIES TIMEOUT 120
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;ARCHES_PYTHON_BINDINGS=${CMAKE_BINARY_DIR}/python")
if(TARGET arches-generator AND TARGET arches-analyzer AND TARGET arches-store)
  set_property(TEST figures.crystallinity APPEND PROPERTY ENVIRONMENT
               "ARCHES_GENERATOR=$<TARGET_FILE:arches-generator>;ARCHES_ANALYZER=$<TARGET_FILE:arches-analyzer>;ARCHES_SMALL_DATA=${small_data}")
  set_tests_properties(figures.crystallinity PROPERTIES FIXTURES_REQUIRED figures_small_db)
endif()

# Coordination from the contact lists (scripts/coordination.py) on hand-built configurations.
add_test(NAME figures.coordination
         COMMAND ${ARCHES_PYTHON} -m unittest -v test_coordination
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(figures.coordination PROPERTIES TIMEOUT 60
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;ARCHES_PYTHON_BINDINGS=${CMAKE_BINARY_DIR}/python")
