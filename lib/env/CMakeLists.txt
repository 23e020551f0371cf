# ecodrive_env: the world stepped by the one closed-loop step (lib/loop) as one vectorised
# environment. No LibTorch, position-independent: the Python extension links it too.
add_library(ecodrive_env
  vec_env.cc
)
target_include_directories(ecodrive_env PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_env PUBLIC ecodrive_loop ecodrive_config ecodrive_world ecodrive_safety
  PRIVATE ecodrive_core ecodrive_warnings)
set_target_properties(ecodrive_env PROPERTIES POSITION_INDEPENDENT_CODE ON)
