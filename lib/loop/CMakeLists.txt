# lib/loop: the one closed-loop step (observe → act → certify → step → tally) and its step
# tally. No LibTorch, position-independent: the Python extension links it through ecodrive_env.
add_library(ecodrive_loop
  step_tally.cc
  certification_stage.cc
  closed_loop_step.cc
)
target_include_directories(ecodrive_loop PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_loop PUBLIC ecodrive_model_assumptions ecodrive_config ecodrive_world ecodrive_safety
  PRIVATE ecodrive_core ecodrive_warnings)
set_target_properties(ecodrive_loop PROPERTIES POSITION_INDEPENDENT_CODE ON)
