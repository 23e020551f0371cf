# Tests of lib/control: every registered controller through the same closed loop (the
# contract), FollowerStopper and the PI controller with saturation against hand calculations.
ecodrive_add_test(control_tests SOURCES controller_contract_test.cc follower_stopper_test.cc adversarial_proposal_test.cc pi_saturation_test.cc policy_settings_test.cc keep_up_guard_test.cc LIBS ecodrive_evaluate)
