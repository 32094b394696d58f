# vsopt: vehicle suspension optimisation harness (Vehsim2d + LFOPC, Dynamic-Q and library optimisers).
cmake_minimum_required(VERSION 3.25)
# C is enabled because CMake's FindHDF5 needs it (docs/development.md).
project(vsopt VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries are linked into the Python module (python/, a shared object) as well as into the
# executables, so they are built position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSOPT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VSOPT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(VSOPT_SANITIZED_MODEL_TESTS "Also build the model tests under ASan and UBSan" ON)
option(VSOPT_SANITIZED_OPTIMISER_TESTS "Also build the optimiser tests under ASan and UBSan" ON)
# `vsopt optimise --mpi`: one optimisation over MPI ranks (optimisers/mpi/, Debian's Open MPI).
# AUTO builds it where MPI is found; ON requires it; OFF leaves it out.
set(VSOPT_MPI AUTO CACHE STRING "Build vsopt optimise --mpi: AUTO, ON or OFF")
set_property(CACHE VSOPT_MPI PROPERTY STRINGS AUTO ON OFF)
option(VSOPT_FUZZ "Build the libFuzzer targets of the file readers (clang only; fuzz/README.md)" OFF)

set(VSOPT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

include(cmake/Dependencies.cmake)

# The libraries, one per top-level folder; dependencies point one way (docs/development.md).
add_subdirectory(model)
add_subdirectory(optimisers)
add_subdirectory(results)
add_subdirectory(python)
add_subdirectory(studies)

if(VSOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VSOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VSOPT_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
