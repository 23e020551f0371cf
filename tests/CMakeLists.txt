# Each room's tests are one GoogleTest executable under tests/<room>/.
# ecodrive_add_test(NAME SOURCES ... LIBS ... [LABELS ...])
function(ecodrive_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main ecodrive_warnings)
  target_compile_definitions(${name} PRIVATE
    ECODRIVE_SHARED_DATA="${ECODRIVE_SHARED_DATA}"
    ECODRIVE_SOURCE_DIR="${ECODRIVE_ROOT}"
    ECODRIVE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endfunction()

# The real data beside the project (../shared/data), configurable.
set(ECODRIVE_SHARED_DATA "${ECODRIVE_ROOT}/../shared/data" CACHE PATH "Directory of the real driving data")

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(world)
add_subdirectory(geometry)
add_subdirectory(safety)
add_subdirectory(rl)
add_subdirectory(control)
add_subdirectory(loop)
add_subdirectory(experiment)
add_subdirectory(falsify)
add_subdirectory(bound)
add_subdirectory(distributed)
add_subdirectory(app)
if(ECODRIVE_HAVE_SUMO)
  add_subdirectory(cosim)
endif()
if(ECODRIVE_BUILD_PYTHON)  # the install test also checks the installed Python package
  add_subdirectory(install)
endif()

# Issue 22's bitwise check against the references of 48c5bb6 (tests/data/bitwise_48c5bb6):
# training + validation, evaluation, SUMO and the Python VecEnv, ~20 s.
if(ECODRIVE_HAVE_SUMO AND ECODRIVE_BUILD_PYTHON)
  add_test(NAME bitwise_48c5bb6 COMMAND ${ECODRIVE_ROOT}/scripts/check_bitwise.sh --build ${CMAKE_BINARY_DIR})
  set_tests_properties(bitwise_48c5bb6 PROPERTIES LABELS slow TIMEOUT 600)
endif()
