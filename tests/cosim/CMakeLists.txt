# Tests of lib/cosim. The co-simulation tests run real SUMO headless through libsumo (a few
# hundred steps each, seconds); built only when libsumo was found.
ecodrive_add_test(cosim_tests
  SOURCES neighbour_change_test.cc cosim_test.cc ring_measures_test.cc ring_test.cc
  LIBS ecodrive_cosim)
# `ecodrive cosim` as a process: exit code 2 for bad input, nothing written.
ecodrive_add_test(cosim_cli_tests SOURCES cosim_cli_test.cc LIBS ecodrive_config)
add_dependencies(cosim_cli_tests ecodrive)
