# GoogleTest suites, one folder per component. ctest runs them all (scripts/run-tests.sh).
function(arches_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock arches_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ARCHES_TEST_DATA=${PROJECT_SOURCE_DIR}/examples")
endfunction()

foreach(suite core schema analyzer generator transport store importer pipeline figures python)
  add_subdirectory(${suite})
endforeach()
