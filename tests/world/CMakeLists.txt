# Tests of lib/world (ecodrive_add_test).
ecodrive_add_test(world_tests
  SOURCES
    dynamics_test.cc
    disturbance_test.cc
    energy_idm_reward_test.cc
    idm_calibration_test.cc
    leader_test.cc
    leader_spike_stitch_test.cc
    time_headway_estimator_test.cc
    vec_world_test.cc
  LIBS ecodrive_world)
