arches_add_test(generator_tests
  SOURCES MotionPaths_TEST.cpp Base_TEST.cpp DropAndRoll_TEST.cpp
          SequentialDeposit_TEST.cpp ConfigurationBuilder_TEST.cpp DropAndRollRegression_TEST.cpp
  LIBS arches_generator arches_analyzer)

# The adversarial constructions of the stress campaign (docs/numerics.md).
arches_add_test(adversarial_turn_tests SOURCES AdversarialTurns_TEST.cpp LIBS arches_generator_stress)

# Shaking cycles: kept in its own executable so its suite runs and times separately.
arches_add_test(shaking_tests SOURCES Shaking_TEST.cpp ShakingDropAndRoll_TEST.cpp LIBS arches_generator arches_analyzer)

# The executable itself (exit codes, files, determinism across processes).
if(TARGET arches-generator)
  arches_add_test(generator_cli_tests SOURCES GeneratorCli_TEST.cpp LIBS arches_schema)
  add_dependencies(generator_cli_tests arches-generator arches-deposit-check arches-cycle-check)
  target_compile_definitions(generator_cli_tests PRIVATE ARCHES_GENERATOR_EXE="$<TARGET_FILE:arches-generator>"
                                                       ARCHES_DEPOSIT_CHECK_EXE="$<TARGET_FILE:arches-deposit-check>"
                                                       ARCHES_CYCLE_CHECK_EXE="$<TARGET_FILE:arches-cycle-check>")
endif()

