# Locates every third-party package ecodrive builds against. Each one comes from a
# Debian 12 package; when one is missing, configuration stops and names the package
# (scripts/setup.sh installs all of them).

function(ecodrive_missing what package)
  message(FATAL_ERROR
    "ecodrive: ${what} was not found. Install it with\n"
    "    sudo apt-get install ${package}\n"
    "or run scripts/setup.sh, which installs every dependency.")
endfunction()

find_package(Eigen3 3.4 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  ecodrive_missing("Eigen 3.4" libeigen3-dev)
endif()

find_package(yaml-cpp QUIET)
if(NOT yaml-cpp_FOUND)
  ecodrive_missing("yaml-cpp" libyaml-cpp-dev)
endif()
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()

find_package(CLI11 QUIET)
if(NOT CLI11_FOUND)
  ecodrive_missing("CLI11" libcli11-dev)
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(NOT IPOPT_FOUND)
  ecodrive_missing("Ipopt (with MUMPS)" coinor-libipopt-dev)
endif()

find_package(Torch QUIET)
if(NOT Torch_FOUND)
  ecodrive_missing("LibTorch" libtorch-dev)
endif()
# Torch's exported flags (ABI and warnings) only for the targets that use it.
add_library(ecodrive_torch INTERFACE)
target_link_libraries(ecodrive_torch INTERFACE ${TORCH_LIBRARIES})
target_include_directories(ecodrive_torch SYSTEM INTERFACE ${TORCH_INCLUDE_DIRS})

# CBLAS for the TD3 networks' hand-written passes (lib/rl/dense_layer.cc): the header and link
# library come from libblas-dev; at run time Debian's libblas.so.3 alternative is OpenBLAS
# (libopenblas0-pthread), the library LibTorch's own matrix products go through.
find_path(ECODRIVE_CBLAS_INCLUDE_DIR cblas.h)
find_library(ECODRIVE_CBLAS_LIBRARY NAMES blas)
if(NOT ECODRIVE_CBLAS_INCLUDE_DIR OR NOT ECODRIVE_CBLAS_LIBRARY)
  ecodrive_missing("CBLAS (cblas.h, libblas.so)" libblas-dev)
endif()
add_library(ecodrive_cblas INTERFACE)
target_link_libraries(ecodrive_cblas INTERFACE ${ECODRIVE_CBLAS_LIBRARY})
target_include_directories(ecodrive_cblas SYSTEM INTERFACE ${ECODRIVE_CBLAS_INCLUDE_DIR})

if(ECODRIVE_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    ecodrive_missing("GoogleTest" libgtest-dev)
  endif()
endif()

if(ECODRIVE_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    ecodrive_missing("Google Benchmark" libbenchmark-dev)
  endif()
endif()

# MPI (OpenMPI from openmpi-bin + libopenmpi-dev) runs sharded evaluations and sweeps over
# ranks. Optional: without it every command runs as one process.
option(ECODRIVE_WITH_MPI "Build with MPI (sharded evaluation, sweeps over ranks)" ON)
if(ECODRIVE_WITH_MPI)
  # The C API through the CXX component (the project enables no C compiler); no C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    message(STATUS "ecodrive: MPI ${MPI_CXX_VERSION} found (${MPIEXEC_EXECUTABLE})")
  else()
    message(WARNING "ecodrive: MPI not found (install openmpi-bin libopenmpi-dev); building without it")
  endif()
endif()
