add_executable(ecodrive
  main.cc
  cmd_config.cc
  cmd_simulate.cc
  cmd_controllers.cc
  cmd_calibrate.cc
  cmd_evaluate.cc
  cmd_sets.cc
  cmd_certify.cc
  cmd_train.cc
  cmd_export.cc
  cmd_sweep.cc
  cmd_falsify.cc
  cmd_bound.cc
  bound_recorded.cc
)
# The default report script of `ecodrive sweep`.
set_source_files_properties(cmd_sweep.cc PROPERTIES COMPILE_DEFINITIONS ECODRIVE_SOURCE_DIR="${ECODRIVE_ROOT}")
target_include_directories(ecodrive PRIVATE ${ECODRIVE_ROOT})
target_link_libraries(ecodrive PRIVATE
  ecodrive_falsify ecodrive_bound ecodrive_sweep ecodrive_train ecodrive_evaluate ecodrive_run ecodrive_safety ecodrive_rl ecodrive_config CLI11::CLI11 ecodrive_warnings)
if(ECODRIVE_HAVE_SUMO)
  target_sources(ecodrive PRIVATE cmd_cosim.cc)
  target_compile_definitions(ecodrive PRIVATE ECODRIVE_HAVE_SUMO=1)
  target_link_libraries(ecodrive PRIVATE ecodrive_cosim)
endif()
