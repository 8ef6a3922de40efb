# The bridge analyzer: a socket-free library (arches_analyzer) and the arches-analyzer executable.
add_library(arches_analyzer STATIC
  src/SupportGraph.cpp
  src/BridgeFinder.cpp
  src/PeriodicUnwrapper.cpp
  src/MainAxis.cpp
  src/BridgeDescriptors.cpp
  src/ConfigurationStatistics.cpp
  src/Crystallinity.cpp
  src/Analyzer.cpp
  src/BridgeTracker.cpp
  src/Invariants.cpp)
target_include_directories(arches_analyzer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arches_analyzer PUBLIC arches_core arches_schema PRIVATE arches_warnings)

# Subcommands live in cli/, one file each, so a `worker` subcommand can be added beside `analyze`.
add_library(arches_analyzer_cli STATIC cli/AnalyzeCommand.cpp)
target_include_directories(arches_analyzer_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(arches_analyzer_cli PUBLIC arches_analyzer CLI11::CLI11 spdlog::spdlog PRIVATE arches_warnings)

add_executable(arches-analyzer main.cpp)
target_link_libraries(arches-analyzer PRIVATE arches_analyzer_cli arches_warnings)

# Synthetic support graphs for property tests and benchmarks (not linked by the executable).
add_library(arches_analyzer_synthetic STATIC synthetic/SyntheticPacking.cpp)
target_include_directories(arches_analyzer_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/synthetic)
target_link_libraries(arches_analyzer_synthetic PUBLIC arches_schema PRIVATE arches_warnings)

# Pipeline worker mode (`arches-analyzer worker`): the same Analyzer behind ZeroMQ sockets.
# Its header lives in worker/, out of the socket-free library's public headers.
add_library(arches_analyzer_worker STATIC worker/Worker.cpp)
target_include_directories(arches_analyzer_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/worker)
target_link_libraries(arches_analyzer_worker PUBLIC arches_analyzer arches_transport PRIVATE arches_warnings)
target_sources(arches_analyzer_cli PRIVATE cli/WorkerCommand.cpp)
target_link_libraries(arches_analyzer_cli PUBLIC arches_analyzer_worker)
