# ecodrive_cosim: ecodrive CAVs inside SUMO's traffic through libsumo (issue 12). Built only
# when libsumo was found (the root CMakeLists.txt decides); sumo_simulation.cc is the one
# file that includes libsumo.
add_library(ecodrive_cosim
  scenario_files.cc
  sumo_simulation.cc
  neighbour_change.cc
  cav_agent.cc
  cosim_run.cc
  cosim_outputs.cc
  leader_recording.cc
  fleet_energy.cc
  ring_measures.cc
  ring_traffic.cc
  ring_outputs.cc
)
target_include_directories(ecodrive_cosim PUBLIC ${ECODRIVE_INCLUDES})
target_include_directories(ecodrive_cosim SYSTEM PRIVATE ${SUMO_INCLUDE_DIR})
target_link_libraries(ecodrive_cosim PUBLIC ecodrive_control ecodrive_loop ecodrive_run ecodrive_config ecodrive_world ecodrive_safety
  PRIVATE ${SUMO_LIBRARY} ecodrive_warnings)
