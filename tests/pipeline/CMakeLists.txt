# Multi-process tests of the pipeline: the real executables on ipc:// endpoints in private temp
# dirs, driven by Python (pyzmq and the generated protobuf bindings). One ctest entry per case.
find_program(ARCHES_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ARCHES_PYTHON3 OR NOT TARGET arches-generator OR NOT TARGET arches-analyzer OR NOT TARGET arches-store)
  message(STATUS "pipeline tests skipped: need python3 and the three executables")
  return()
endif()
foreach(test_case
    EndToEnd.test_end_to_end_two_generators_two_workers
    Failures.test_analyzer_sigkill_mid_run
    Failures.test_store_sigkill_and_restart
    Replay.test_replay_twice
    Tracking.test_tracks_in_the_pipeline_replays_and_a_still_deposit
    Shutdown.test_sigterm_flushes_what_was_received
    Resume.test_stopped_killed_resumed_and_extended_run_loses_nothing
    BadInput.test_bad_input_on_every_socket
    ProtocolAbuse.test_forged_control_and_results_are_refused
    Curve.test_authenticated_pipeline_refuses_strangers
    Errors.test_one_line_errors_exit_codes_and_replay_timeout)
  add_test(NAME pipeline.${test_case}
           COMMAND ${ARCHES_PYTHON3} -m unittest -v pipeline_test.${test_case}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(pipeline.${test_case} PROPERTIES
    TIMEOUT 600   # a hang guard above the harness's own 120 s waits, not a speed limit
    ENVIRONMENT "ARCHES_BUILD_DIR=${CMAKE_BINARY_DIR};ARCHES_GENERATOR=$<TARGET_FILE:arches-generator>;ARCHES_ANALYZER=$<TARGET_FILE:arches-analyzer>;ARCHES_STORE=$<TARGET_FILE:arches-store>;PYTHONDONTWRITEBYTECODE=1")
endforeach()
