# arches_store: the SQLite store (schema, writer, stream tracking, replay selection, exports)
# bridge tracking through time and its service loop; arches-store is the executable (serve, replay,
# export, summary, track, keygen).
add_library(arches_store STATIC
  src/BridgeTracking.cpp
  src/Exporter.cpp
  src/ReplaySelection.cpp
  src/ResultCheck.cpp
  src/Schema.cpp
  src/Sqlite.cpp
  src/SqliteWriter.cpp
  src/StoreService.cpp
  src/StoreSummary.cpp
  src/StreamTracker.cpp)
target_include_directories(arches_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arches_store
  PUBLIC arches_schema arches_transport arches_analyzer
  PRIVATE SQLite::SQLite3 spdlog::spdlog arches_warnings)

# Subcommands live in cli/, one file per group, so main.cpp stays a registry.
add_library(arches_store_cli STATIC cli/ServeCommand.cpp cli/ProducerCommands.cpp cli/DatabaseCommands.cpp)
target_include_directories(arches_store_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(arches_store_cli PUBLIC arches_store CLI11::CLI11 PRIVATE spdlog::spdlog arches_warnings)
target_compile_definitions(arches_store_cli PRIVATE ARCHES_VERSION="${ARCHES_VERSION_STRING}")

add_executable(arches-store main.cpp)
target_link_libraries(arches-store PRIVATE arches_store_cli spdlog::spdlog arches_warnings)
target_compile_definitions(arches-store PRIVATE ARCHES_VERSION="${ARCHES_VERSION_STRING}")
