# ecodrive_rl: the TD3 agent (LibTorch + config only; knows nothing of MPC or the world).
add_library(ecodrive_rl
  tensor_io.cc
  observation_normalizer.cc
  small_gemm.cc
  transpose.cc
  dense_layer.cc
  actor.cc
  twin_critic.cc
  flat_parameters.cc
  flat_adam.cc
  replay_buffer.cc
  td3_agent.cc
  torchscript_policy.cc
  math_threads.cc
  side_thread.cc
)
target_include_directories(ecodrive_rl PUBLIC ${ECODRIVE_INCLUDES})
find_package(Threads REQUIRED)
target_link_libraries(ecodrive_rl PUBLIC ecodrive_core ecodrive_config ecodrive_torch PRIVATE ecodrive_cblas Threads::Threads ecodrive_warnings ${CMAKE_DL_LIBS})
# Lets the fused Adam loop vectorise std::sqrt (no errno side effect needed); no FMA
# contraction, so that its AVX-512, AVX2 and generic clones give the same bits.
set_source_files_properties(flat_adam.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
