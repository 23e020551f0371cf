# ecodrive_run: what a run keeps on disk and how it stops (lib/run/README.md): run
# directories and their lock, atomic files, checksummed checkpoints, metrics logs, progress,
# signals. No LibTorch.
add_library(ecodrive_run
  atomic_file.cc
  checkpoint.cc
  checkpoint_store.cc
  run_directory.cc
  run_lock.cc
  metrics_log.cc
  progress_reporter.cc
  stop_signal.cc
)
target_include_directories(ecodrive_run PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_run PUBLIC ecodrive_config PRIVATE ecodrive_core ecodrive_warnings)
