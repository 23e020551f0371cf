# Tests of lib/geometry (ecodrive_add_test).
ecodrive_add_test(geometry_tests
  SOURCES polyhedron2d_test.cc invariant_sets_test.cc robust_control_invariant_test.cc
  LIBS ecodrive_geometry)
