# ecodrive_safety: LQR, tube sets, the tube MPC QP (fast active-set path + Ipopt adapter),
# batch certification and the tube monitor.
add_library(ecodrive_safety
  error_dynamics.cc
  lqr.cc
  tube_sets.cc
  condensed_qp.cc
  tube_qp.cc
  staged_rows.cc
  dual_active_set.cc
  exact_intervention.cc
  ipopt_qp_solver.cc
  tube_mpc.cc
  thread_pool.cc
  certifier.cc
  tube_monitor.cc
  brake_backup.cc
  tube_sets_json.cc
  certify_csv.cc
)
target_include_directories(ecodrive_safety PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_safety PUBLIC ecodrive_geometry ecodrive_config Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT ecodrive_core ecodrive_warnings)
find_package(Threads REQUIRED)
target_link_libraries(ecodrive_safety PUBLIC Threads::Threads)
