# The shared core: periodic box, cell list, support forces, random stream.
arches_add_test(core_tests SOURCES PeriodicBox_TEST.cpp CellList_TEST.cpp SupportForces_TEST.cpp Random_TEST.cpp
  LIBS arches_core)
