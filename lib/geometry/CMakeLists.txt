# Polytopes (2-D H-representation, support functions, vertices) and invariant sets.
add_library(ecodrive_geometry
  polyhedron2d.cc
  invariant_sets.cc
  robust_control_invariant.cc
)
target_include_directories(ecodrive_geometry PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_geometry PUBLIC Eigen3::Eigen PRIVATE ecodrive_warnings)
