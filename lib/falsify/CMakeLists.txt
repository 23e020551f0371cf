# ecodrive_falsify: the falsifier (lib/falsify/README.md). Runs the real closed loop, so it
# links the world, the certifier and the controllers (rmpc_rl: LibTorch, via lib/control).
add_library(ecodrive_falsify
  falsification_case.cc
  falsifier.cc
  falsify_report.cc
  leader_families.cc
  start_state.cc
)
target_include_directories(ecodrive_falsify PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_falsify PUBLIC ecodrive_config ecodrive_world ecodrive_safety ecodrive_loop ecodrive_control
  PRIVATE ecodrive_warnings)
