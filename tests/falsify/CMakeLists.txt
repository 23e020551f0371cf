# Tests of lib/falsify and of the world's measurement-noise modes it needs (ecodrive_add_test).
ecodrive_add_test(falsify_tests
  SOURCES leader_families_test.cc start_state_test.cc measurement_noise_test.cc falsifier_test.cc
  LIBS ecodrive_falsify ecodrive_config)
