# Every dependency comes from Debian 12's packages (docs/development.md). A missing one
# stops the configuration with the package to install.
include(FindPkgConfig)

macro(vsopt_require found package)
  if(NOT ${found})
    message(FATAL_ERROR "vsopt: ${ARGN} not found; install it with: apt-get install ${package} "
                        "(or run ./setup.sh, which installs everything)")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
vsopt_require(Eigen3_FOUND libeigen3-dev "Eigen 3.4")
find_package(tomlplusplus QUIET)
vsopt_require(tomlplusplus_FOUND libtomlplusplus-dev "toml++")
find_package(CLI11 QUIET)
vsopt_require(CLI11_FOUND libcli11-dev "CLI11")
find_package(nlohmann_json 3 QUIET)
vsopt_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann_json")
find_package(fmt QUIET)
vsopt_require(fmt_FOUND libfmt-dev "fmt")
# nlopt_cxx, not plain nlopt: Debian's plain build lacks the C++ algorithms (docs/development.md).
find_package(NLopt QUIET CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
if(NOT NLopt_FOUND)
  find_package(NLopt QUIET CONFIG)
endif()
vsopt_require(NLopt_FOUND libnlopt-cxx-dev "NLopt (nlopt_cxx)")
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
vsopt_require(IPOPT_FOUND coinor-libipopt-dev "Ipopt (pkg-config ipopt)")
find_package(Ceres QUIET)
vsopt_require(Ceres_FOUND libceres-dev "Ceres Solver")
# pagmo2 (the pagmo: optimisers, optimisers/pagmo/); its config finds Boost and TBB itself.
find_package(Pagmo QUIET)
vsopt_require(Pagmo_FOUND libpagmo-dev "pagmo2")
find_package(HDF5 QUIET COMPONENTS C)
vsopt_require(HDF5_FOUND libhdf5-dev "HDF5")
# results/ opens HDF5 on first use (results/hdf5_api.hpp), by the soname of the library found.
foreach(library ${HDF5_C_LIBRARIES})
  if(library MATCHES "/libhdf5[^/]*\\.so$")
    set(VSOPT_HDF5_LIBRARY_FILE ${library})
  endif()
endforeach()
execute_process(COMMAND objdump -p ${VSOPT_HDF5_LIBRARY_FILE} OUTPUT_VARIABLE hdf5_dynamic
                ERROR_QUIET)
string(REGEX MATCH "SONAME +([^\n]+)" hdf5_soname_line "${hdf5_dynamic}")
set(VSOPT_HDF5_SONAME "${CMAKE_MATCH_1}")
if(NOT VSOPT_HDF5_SONAME)
  message(FATAL_ERROR "vsopt: no SONAME found in HDF5's library '${VSOPT_HDF5_LIBRARY_FILE}' "
                      "(objdump -p, from binutils)")
endif()
find_package(Threads REQUIRED)
# Highway (headers): the SIMD loops, compiled per target and chosen at run time
# (model/simd_dispatch.hpp).
find_package(hwy QUIET)
vsopt_require(hwy_FOUND libhwy-dev "Highway")

# Open MPI (libopenmpi-dev) for `vsopt optimise --mpi`; optional (VSOPT_MPI in CMakeLists.txt).
set(VSOPT_HAVE_MPI OFF)
if(NOT VSOPT_MPI STREQUAL "OFF")
  find_package(MPI QUIET COMPONENTS C)
  if(VSOPT_MPI STREQUAL "ON")
    vsopt_require(MPI_C_FOUND "libopenmpi-dev openmpi-bin" "MPI (-DVSOPT_MPI=ON)")
  endif()
  set(VSOPT_HAVE_MPI ${MPI_C_FOUND})
endif()
message(STATUS "vsopt: vsopt optimise --mpi: ${VSOPT_HAVE_MPI} (VSOPT_MPI=${VSOPT_MPI})")

if(VSOPT_BUILD_TESTS)
  find_package(GTest QUIET)
  vsopt_require(GTest_FOUND "libgtest-dev libgmock-dev" "GoogleTest")
endif()
if(VSOPT_BUILD_BENCH)
  find_package(benchmark QUIET)
  vsopt_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()

# Sources of a folder: every .cpp below it except tests, found again when files are added.
function(vsopt_sources out dir)
  file(GLOB_RECURSE found CONFIGURE_DEPENDS "${dir}/*.cpp")
  list(FILTER found EXCLUDE REGEX "/main\\.cpp$")
  set(${out} ${found} PARENT_SCOPE)
endfunction()
