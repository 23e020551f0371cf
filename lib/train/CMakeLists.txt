# ecodrive_train: the TD3 training loop with validation and policy export (lib/train/README.md).
add_library(ecodrive_train
  episode_record.cc
  fallback_event.cc
  training_counters.cc
  training_checkpoint.cc
  policy_validation.cc
  validation_tracker.cc
  policy_export.cc
  run_policy_export.cc
  trainer.cc
)
target_include_directories(ecodrive_train PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_train
  PUBLIC ecodrive_run ecodrive_control ecodrive_loop ecodrive_config ecodrive_world ecodrive_safety ecodrive_rl
    ecodrive_torch ${CMAKE_DL_LIBS}
  PRIVATE ecodrive_evaluate ecodrive_core ecodrive_warnings)
