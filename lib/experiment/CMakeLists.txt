# ecodrive_env: the world stepped by the one closed-loop step (lib/loop) as one vectorised
# environment. No LibTorch, position-independent: the Python extension links it too.
add_library(ecodrive_env
  vec_env.cc
)
target_include_directories(ecodrive_env PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_env PUBLIC ecodrive_loop ecodrive_config ecodrive_world ecodrive_safety
  PRIVATE ecodrive_core ecodrive_warnings)
set_target_properties(ecodrive_env PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ecodrive_experiment: controllers, training loop, evaluation, run directories, checkpoints,
# metrics (uses every other room). Sources are listed explicitly below.
add_library(ecodrive_experiment
  # run directories, checkpoints, metrics, training (training engineer)
  atomic_file.cc
  checkpoint.cc
  checkpoint_store.cc
  run_directory.cc
  run_lock.cc
  metrics_log.cc
  progress_reporter.cc
  stop_signal.cc
  episode_record.cc
  policy_export.cc
  policy_validation.cc
  steady_state_energy.cc
  validation_tracker.cc
  trainer.cc
  # episode runner, trajectories (world engineer)
  episode_runner.cc
)
target_include_directories(ecodrive_experiment PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_experiment
  PUBLIC ecodrive_control ecodrive_env ecodrive_config ecodrive_distributed ecodrive_world ecodrive_safety ecodrive_rl ecodrive_torch ${CMAKE_DL_LIBS}
  PRIVATE ecodrive_core ecodrive_warnings)
# evaluation: cases, runner, Table IV summary (evaluation engineer)
target_sources(ecodrive_experiment PRIVATE evaluation_cases.cc evaluation.cc evaluation_summary.cc case_result_bytes.cc
  recorded_follower.cc)
# sweeps: jobs of a sweep file over the ranks, their ledger and the tables over seeds
target_sources(ecodrive_experiment PRIVATE sweep_spec.cc sweep_ledger.cc sweep_runner.cc sweep_aggregate.cc)
