# Tests of lib/experiment (ecodrive_add_test).
ecodrive_add_test(experiment_tests
  SOURCES
    checkpoint_test.cc
    run_directory_test.cc
    # TEMPORARY until the ecodrive_experiment target exists: compile the sources here.
    ${ECODRIVE_ROOT}/lib/experiment/atomic_file.cc
    ${ECODRIVE_ROOT}/lib/experiment/checksum.cc
    ${ECODRIVE_ROOT}/lib/experiment/checkpoint.cc
    ${ECODRIVE_ROOT}/lib/experiment/checkpoint_store.cc
    ${ECODRIVE_ROOT}/lib/experiment/run_directory.cc
    ${ECODRIVE_ROOT}/lib/experiment/metrics_log.cc
    ${ECODRIVE_ROOT}/lib/experiment/progress_reporter.cc
    ${ECODRIVE_ROOT}/lib/experiment/stop_signal.cc
  LIBS ecodrive_config)
