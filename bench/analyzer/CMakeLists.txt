# bench_analyzer: docs/analyzer.md lists the command and the figures measured with it.
add_executable(bench_analyzer AnalyzerBenchmark.cpp)
target_link_libraries(bench_analyzer PRIVATE arches_analyzer arches_analyzer_synthetic benchmark::benchmark arches_bench_common arches_warnings)
add_executable(bench_tracking TrackingBenchmark.cpp)
target_link_libraries(bench_tracking PRIVATE arches_analyzer benchmark::benchmark arches_bench_common arches_warnings)
