arches_add_test(analyzer_tests
  SOURCES MainAxis_TEST.cpp BridgeGeometry_TEST.cpp Properties_TEST.cpp Analyzer_TEST.cpp BridgeTracker_TEST.cpp
          Crystallinity_TEST.cpp Polydisperse_TEST.cpp
  LIBS arches_analyzer arches_analyzer_synthetic)

# The executable's file mode and exit codes, driven as a subprocess.
arches_add_test(analyzer_cli_tests SOURCES AnalyzerCli_TEST.cpp LIBS arches_analyzer)
target_compile_definitions(analyzer_cli_tests PRIVATE ARCHES_ANALYZER_EXE="$<TARGET_FILE:arches-analyzer>"
                                                       ARCHES_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(analyzer_cli_tests arches-analyzer)
