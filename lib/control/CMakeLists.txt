# lib/control: what a controller is (the interface, the registry of every controller, the
# controllers themselves) and the checks of a certified controller's model assumptions.

# ecodrive_model_assumptions: no LibTorch, position-independent (the Python extension links
# it through ecodrive_env).
add_library(ecodrive_model_assumptions model_assumptions.cc)
target_include_directories(ecodrive_model_assumptions PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_model_assumptions PUBLIC ecodrive_config ecodrive_world
  PRIVATE ecodrive_warnings)
set_target_properties(ecodrive_model_assumptions PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ecodrive_controller_table: what every controller is (name, certified, needs a policy, default
# scenario), without LibTorch, position-independent: the Python extension exposes it.
add_library(ecodrive_controller_table controller_table.cc)
target_include_directories(ecodrive_controller_table PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_controller_table PUBLIC ecodrive_config PRIVATE ecodrive_warnings)
set_target_properties(ecodrive_controller_table PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ecodrive_control: the controllers and their factories (LibTorch for the policies).
add_library(ecodrive_control
  controller_registry.cc
  controller_spec.cc
  policy_settings.cc
  certified_controller.cc
  idm_controller.cc
  rmpc_controller.cc
  policy_controller.cc
)
target_include_directories(ecodrive_control PUBLIC ${ECODRIVE_INCLUDES})
target_link_libraries(ecodrive_control
  PUBLIC ecodrive_controller_table ecodrive_model_assumptions ecodrive_config ecodrive_world ecodrive_safety ecodrive_rl ecodrive_torch
  PRIVATE ecodrive_warnings)
