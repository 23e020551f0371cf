# Tests of lib/safety (ecodrive_add_test).
ecodrive_add_test(safety_tests
  SOURCES tube_sets_test.cc tube_mpc_test.cc dual_active_set_test.cc closed_loop_test.cc certify_csv_test.cc
    brake_backup_test.cc safe_formulation_test.cc min_intervention_test.cc staged_rows_test.cc
    tube_sets_errors_test.cc brake_savable_test.cc exact_intervention_test.cc savable_invariant_test.cc
  LIBS ecodrive_safety)
ecodrive_add_test(safety_slow_tests
  SOURCES closed_loop_sweep_test.cc exact_intervention_slow_test.cc
  LIBS ecodrive_safety
  LABELS slow)
