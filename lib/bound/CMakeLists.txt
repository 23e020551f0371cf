# ecodrive_bound: the clairvoyant bound's NLP (lib/bound/README.md). World config + Ipopt only.
add_library(ecodrive_bound
  clairvoyant_bound.cc
  world_problem.cc
  recorded_problem.cc
)
target_include_directories(ecodrive_bound PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_bound PUBLIC ecodrive_config ecodrive_world
  PRIVATE PkgConfig::IPOPT ecodrive_warnings)
