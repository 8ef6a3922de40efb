# Importers of other codes' packings (LAMMPS / LIGGGHTS dumps, extended XYZ): a socket-free
# library (arches_importer) and the arches-import executable.
add_library(arches_importer STATIC
  src/TextLines.cpp
  src/LammpsDump.cpp
  src/ExtendedXyz.cpp
  src/SupportInference.cpp
  src/ImportedConfiguration.cpp)
target_include_directories(arches_importer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arches_importer PUBLIC arches_core arches_schema PRIVATE arches_warnings)
target_compile_definitions(arches_importer PRIVATE ARCHES_VERSION="${ARCHES_VERSION_STRING}")

add_library(arches_importer_cli STATIC cli/ImportCommand.cpp)
target_include_directories(arches_importer_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(arches_importer_cli PUBLIC arches_importer CLI11::CLI11 spdlog::spdlog PRIVATE arches_warnings)

add_executable(arches-import main.cpp)
target_link_libraries(arches-import PRIVATE arches_importer_cli arches_warnings)
