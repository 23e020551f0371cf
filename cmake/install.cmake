# `cmake --install build --prefix P` installs the ecodrive CLI, the libraries with their
# headers, a CMake package and the Python package, so that another project can use the
# certifier without copying sources:
#   find_package(ecodrive REQUIRED COMPONENTS safety)   # the certifier (no LibTorch)
#   target_link_libraries(my_app PRIVATE ecodrive::safety)
# `find_package(ecodrive)` without components loads every library (it then needs LibTorch,
# and MPI / libsumo where this build used them). Headers keep the repository's include paths
# (#include "lib/safety/tube_mpc.h") under P/include/ecodrive.
include(CMakePackageConfigHelpers)
set(ECODRIVE_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ecodrive)

# Component "safety": the certification layer and what it links.
set(ecodrive_safety_component ecodrive_warnings ecodrive_core ecodrive_config ecodrive_geometry ecodrive_safety)
# Component "all": every other library.
set(ecodrive_all_component ecodrive_torch ecodrive_cblas ecodrive_world ecodrive_distributed ecodrive_rl
  ecodrive_model_assumptions ecodrive_loop ecodrive_controller_table ecodrive_control ecodrive_env ecodrive_run
  ecodrive_evaluate ecodrive_train ecodrive_sweep ecodrive_falsify
  ecodrive_bound)
if(ECODRIVE_HAVE_SUMO)
  list(APPEND ecodrive_all_component ecodrive_cosim)
endif()
foreach(target IN LISTS ecodrive_safety_component ecodrive_all_component)
  string(REPLACE "ecodrive_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})  # ecodrive::safety, ...
endforeach()

foreach(component safety all)
  install(TARGETS ${ecodrive_${component}_component} EXPORT ecodrive-${component}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ecodrive)
  install(EXPORT ecodrive-${component}-targets NAMESPACE ecodrive:: DESTINATION ${ECODRIVE_CMAKE_INSTALL_DIR})
endforeach()
install(DIRECTORY ${ECODRIVE_ROOT}/lib/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ecodrive/lib
  FILES_MATCHING PATTERN "*.h" PATTERN "*.inc")

set(ECODRIVE_INSTALLED_WITH_MPI OFF)
if(MPI_CXX_FOUND)
  set(ECODRIVE_INSTALLED_WITH_MPI ON)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/ecodriveConfig.cmake.in
  ${CMAKE_BINARY_DIR}/ecodriveConfig.cmake INSTALL_DESTINATION ${ECODRIVE_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/ecodriveConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/ecodriveConfig.cmake ${CMAKE_BINARY_DIR}/ecodriveConfigVersion.cmake
  DESTINATION ${ECODRIVE_CMAKE_INSTALL_DIR})

install(TARGETS ecodrive RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
