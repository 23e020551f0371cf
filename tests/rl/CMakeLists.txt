# Tests of lib/rl (ecodrive_add_test).
ecodrive_add_test(rl_tests
  SOURCES modules_test.cc small_gemm_test.cc td3_agent_test.cc transpose_test.cc torchscript_policy_test.cc
  LIBS ecodrive_rl ecodrive_torch)
