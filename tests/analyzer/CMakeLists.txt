arches_add_test(analyzer_tests
  SOURCES MainAxis_TEST.cpp BridgeGeometry_TEST.cpp
  LIBS arches_analyzer)
