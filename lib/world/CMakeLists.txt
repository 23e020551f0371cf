# ecodrive_world: the simulated PV → CAV → HDV world (SPEC §1–§7). Depends on core + config + Eigen only.
add_library(ecodrive_world
  car_following.cc
  csv_table.cc
  disturbance.cc
  energy.cc
  idm.cc
  idm_calibration.cc
  leader_loaders.cc
  leader_profile.cc
  reward.cc
  time_headway_estimator.cc
  vec_world.cc
)
target_include_directories(ecodrive_world PUBLIC ${ECODRIVE_INCLUDES})
find_package(Threads REQUIRED)
target_link_libraries(ecodrive_world PUBLIC ecodrive_config Eigen3::Eigen Threads::Threads PRIVATE ecodrive_core ecodrive_warnings)
