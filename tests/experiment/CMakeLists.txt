# Tests of lib/experiment (ecodrive_add_test).
ecodrive_add_test(experiment_tests
  SOURCES
    checkpoint_test.cc
    run_directory_test.cc
    trainer_test.cc
  LIBS ecodrive_experiment)
