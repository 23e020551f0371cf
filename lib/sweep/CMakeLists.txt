# ecodrive_sweep: the jobs of a sweep file over the ranks, their ledger and the tables over
# seeds (lib/sweep/README.md).
add_library(ecodrive_sweep
  sweep_spec.cc
  sweep_ledger.cc
  sweep_runner.cc
  sweep_aggregate.cc
)
target_include_directories(ecodrive_sweep PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_sweep
  PUBLIC ecodrive_config
  PRIVATE ecodrive_train ecodrive_evaluate ecodrive_run ecodrive_distributed ecodrive_control ecodrive_world
    ecodrive_core ecodrive_warnings)
