# ecodrive_evaluate: one episode with its trace, the evaluation protocol (cases × controllers
# on a thread pool, sharded over ranks) and its reports (lib/evaluate/README.md).
add_library(ecodrive_evaluate
  episode_runner.cc
  evaluation_cases.cc
  recorded_follower.cc
  steady_state_energy.cc
  evaluation.cc
  case_result_bytes.cc
  evaluation_summary.cc
)
target_include_directories(ecodrive_evaluate PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_evaluate
  PUBLIC ecodrive_control ecodrive_loop ecodrive_config ecodrive_world ecodrive_safety
  PRIVATE ecodrive_run ecodrive_distributed ecodrive_core ecodrive_warnings)
