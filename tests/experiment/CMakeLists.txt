# Tests of lib/run, lib/train, lib/evaluate and lib/sweep (ecodrive_add_test).
ecodrive_add_test(experiment_tests
  SOURCES
    checkpoint_test.cc
    progress_reporter_test.cc
    run_directory_test.cc
    steady_state_energy_test.cc
    trainer_test.cc
    training_parts_test.cc
    validation_test.cc
  LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run)
# The real `ecodrive train` process killed and resumed (needs the binary).
ecodrive_add_test(train_process_tests SOURCES train_process_test.cc LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run)
add_dependencies(train_process_tests ecodrive)
# >= 20 SIGKILLs at random times (half mid-write), each continued and compared bitwise.
ecodrive_add_test(train_kill_trials_tests SOURCES train_kill_trials_test.cc LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run LABELS slow)
add_dependencies(train_kill_trials_tests ecodrive)
# Controllers, episode runner and trajectory CSV (world engineer).
ecodrive_add_test(experiment_runner_tests SOURCES episode_runner_test.cc controller_factory_test.cc LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run)

# Evaluation: cases, metrics, Table IV summary, report script (evaluation engineer).
ecodrive_add_test(evaluation_tests SOURCES evaluation_test.cc LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run)

# The safety room's own car-following matrices against the world's (safety engineer).
ecodrive_add_test(safety_world_tests SOURCES safety_world_consistency_test.cc LIBS ecodrive_safety ecodrive_world)

# Sweeps: sweep files, the sequential runner, resume and the tables over seeds.
ecodrive_add_test(sweep_tests SOURCES sweep_test.cc LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run)
# The safe formulation in closed loop through VecWorld and the certification stage.
ecodrive_add_test(certified_closed_loop_tests SOURCES certified_closed_loop_test.cc LIBS ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run)
