# The Python package `ecodrive`: the pybind11 extension ecodrive._core plus the pure-Python
# sources of python/ecodrive/, assembled in build/python/ecodrive/ so that
#   PYTHONPATH=build/python /usr/bin/python3 -c 'import ecodrive'
# works after the normal build. Debian's Python 3.11 (/usr/bin/python3, which has numpy and
# torch), never an interpreter that happens to be first on PATH.
set(ECODRIVE_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter the extension is built for and tested with")
set(Python_EXECUTABLE ${ECODRIVE_PYTHON})
set(PYTHON_EXECUTABLE ${ECODRIVE_PYTHON})
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  ecodrive_missing("pybind11" "pybind11-dev python3-pybind11")
endif()

# A shared module links the static libraries below: they must be position-independent.
set_target_properties(ecodrive_config ecodrive_world ecodrive_geometry ecodrive_safety ecodrive_model_assumptions ecodrive_env
  ecodrive_controller_table
  PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(ECODRIVE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(ecodrive_python_core NO_EXTRAS  # no LTO: a faster link, the work is in the static libraries
  bindings/module.cc
  bindings/config_binding.cc
  bindings/vec_env_binding.cc
  bindings/certifier_binding.cc
  bindings/controller_binding.cc
)
target_include_directories(ecodrive_python_core PRIVATE ${ECODRIVE_ROOT})
target_link_libraries(ecodrive_python_core PRIVATE ecodrive_env ecodrive_controller_table ecodrive_safety ecodrive_config ecodrive_warnings)
set_target_properties(ecodrive_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${ECODRIVE_PYTHON_DIR}/ecodrive)

# The pure-Python modules, copied next to the extension at build time.
set(ECODRIVE_PYTHON_SOURCES
  ecodrive/__init__.py
  ecodrive/spaces.py
  ecodrive/vec_env.py
  ecodrive/certifier.py
  ecodrive/policy.py
  ecodrive/gymnasium_adapter.py
)
set(copied)
foreach(f ${ECODRIVE_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${ECODRIVE_PYTHON_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${ECODRIVE_PYTHON_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND copied ${ECODRIVE_PYTHON_DIR}/${f})
endforeach()
add_custom_target(ecodrive_python ALL DEPENDS ${copied} ecodrive_python_core)

# cmake --install: the package under P/lib/python3.X/site-packages/ecodrive (PYTHONPATH=that).
set(ECODRIVE_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
  CACHE PATH "Where cmake --install puts the Python package ecodrive (relative: to the prefix)")
install(TARGETS ecodrive_python_core LIBRARY DESTINATION ${ECODRIVE_PYTHON_INSTALL_DIR}/ecodrive)
foreach(f ${ECODRIVE_PYTHON_SOURCES})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/${f} DESTINATION ${ECODRIVE_PYTHON_INSTALL_DIR}/ecodrive)
endforeach()

if(ECODRIVE_BUILD_TESTS)
  # pytest suite (python/tests): VecEnv against `ecodrive simulate`, Certifier against
  # `ecodrive certify`, bad inputs; it runs the CLI, so it needs the executable built.
  add_test(NAME python_tests
    COMMAND ${ECODRIVE_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    LABELS unit
    ENVIRONMENT "PYTHONPATH=${ECODRIVE_PYTHON_DIR};ECODRIVE_BIN=$<TARGET_FILE:ecodrive>;ECODRIVE_SOURCE_DIR=${ECODRIVE_ROOT};OPENBLAS_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1")
endif()
