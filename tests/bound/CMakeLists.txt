# Tests of lib/bound (the clairvoyant bound); the controller references need lib/control.
ecodrive_add_test(bound_tests
  SOURCES clairvoyant_bound_test.cc recorded_problem_test.cc
  LIBS ecodrive_bound ecodrive_evaluate ecodrive_config)
