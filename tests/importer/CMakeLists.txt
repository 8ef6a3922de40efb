# The importers: readers, support inference, and the round trip through the store's LAMMPS export.
arches_add_test(importer_tests SOURCES Readers_TEST.cpp SupportInference_TEST.cpp RoundTrip_TEST.cpp
          PolydisperseImport_TEST.cpp
  LIBS arches_importer arches_generator arches_store arches_analyzer)

if(TARGET arches-import)
  arches_add_test(importer_cli_tests SOURCES ImportCli_TEST.cpp LIBS arches_schema)
  add_dependencies(importer_cli_tests arches-import)
  target_compile_definitions(importer_cli_tests PRIVATE ARCHES_IMPORT_EXE="$<TARGET_FILE:arches-import>")
endif()
