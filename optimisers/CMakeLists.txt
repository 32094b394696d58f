# The objective and optimiser interfaces, the counting harness, LFOPC, Dynamic-Q, the library
# adapters (NLopt, Ipopt, Ceres, pagmo2) and the analytic test problems. Knows nothing of vehicles.
#
# libvsopt_optimisers.so is the core. Each library family is a plug-in of its own,
# libvsopt_<family>.so beside it, opened on first use (family_plugins.hpp): a process that runs
# no library optimiser never loads NLopt, Ipopt, Ceres or pagmo (about 18 ms of start-up).
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
list(FILTER sources EXCLUDE REGEX "/mpi/")  # vsopt_mpi below, only with MPI

# family: the plug-in's sources and the library it links.
set(plugin_nlopt_sources nlopt/nlopt_optimiser.cpp)
set(plugin_nlopt_library NLopt::nlopt_cxx)
set(plugin_ipopt_sources ipopt/ipopt_optimiser.cpp)
set(plugin_ipopt_library PkgConfig::IPOPT)
set(plugin_ceres_sources ceres/ceres_optimiser.cpp)
set(plugin_ceres_library Ceres::ceres)
# pagmo's: the optimisers, the exact hypervolume of the fronts and the CEC 2006 problems.
set(plugin_pagmo_sources pagmo/pagmo_optimiser.cpp pagmo/pagmo_plugin.cpp problems/cec2006.cpp)
set(plugin_pagmo_library Pagmo::pagmo)
set(VSOPT_OPTIMISER_FAMILIES nlopt ipopt ceres pagmo CACHE INTERNAL "The plug-in families")

set(core_sources ${sources})
foreach(family ${VSOPT_OPTIMISER_FAMILIES})
  list(TRANSFORM plugin_${family}_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  list(REMOVE_ITEM core_sources ${plugin_${family}_sources})
endforeach()
# Every source, the plug-ins' included: the sanitized tests build them into one executable, where
# the linked entry points are used instead of the plug-ins (family_plugins.hpp).
set(VSOPT_OPTIMISER_SOURCES ${sources} CACHE INTERNAL
    "Optimiser sources, also built sanitized by tests/")

# The versions the plug-ins are built against, recorded in result files without opening them
# (library_versions.cpp); an interface target so that the sanitized build has them too.
add_library(vsopt_library_versions INTERFACE)
target_compile_definitions(vsopt_library_versions INTERFACE
                           VSOPT_NLOPT_VERSION="${NLopt_VERSION}"
                           VSOPT_IPOPT_VERSION="${IPOPT_VERSION}"
                           VSOPT_CERES_VERSION="${Ceres_VERSION}")

# Our shared objects go to <build>/lib, the plug-ins beside the core that opens them.
set(VSOPT_LIBRARY_DIR ${PROJECT_BINARY_DIR}/lib)
add_library(vsopt_optimisers SHARED ${core_sources})
target_include_directories(vsopt_optimisers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_optimisers PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE vsopt_library_versions ${CMAKE_DL_LIBS})
target_compile_options(vsopt_optimisers PRIVATE ${VSOPT_WARNINGS})
# --no-undefined: a symbol the core needs from a plug-in (other than the weak entry points) fails
# the link here rather than at run time.
target_link_options(vsopt_optimisers PRIVATE -Wl,--no-undefined)
set_target_properties(vsopt_optimisers PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VSOPT_LIBRARY_DIR})
install(TARGETS vsopt_optimisers LIBRARY DESTINATION lib)

foreach(family ${VSOPT_OPTIMISER_FAMILIES})
  add_library(vsopt_${family} SHARED ${plugin_${family}_sources})
  target_link_libraries(vsopt_${family} PUBLIC vsopt_optimisers PRIVATE ${plugin_${family}_library})
  target_compile_options(vsopt_${family} PRIVATE ${VSOPT_WARNINGS})
  target_link_options(vsopt_${family} PRIVATE -Wl,--no-undefined)
  set_target_properties(vsopt_${family} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VSOPT_LIBRARY_DIR}
                        INSTALL_RPATH "$ORIGIN")
  install(TARGETS vsopt_${family} LIBRARY DESTINATION lib)
endforeach()

# vsopt_needs_plugins(target): `target` may open any plug-in, so they are built before it.
function(vsopt_needs_plugins target)
  foreach(family ${VSOPT_OPTIMISER_FAMILIES})
    add_dependencies(${target} vsopt_${family})
  endforeach()
  if(TARGET vsopt_mpi)
    add_dependencies(${target} vsopt_mpi)
  endif()
endfunction()

# One optimisation over MPI ranks (mpi/): a plug-in of its own, opened by `optimise --mpi` only
# (mpi/mpi_plugin.hpp), so that only that command loads Open MPI.
if(VSOPT_HAVE_MPI)
  add_library(vsopt_mpi SHARED mpi/mpi_evaluator.cpp mpi/mpi_plugin.cpp)
  target_link_libraries(vsopt_mpi PUBLIC vsopt_optimisers PRIVATE MPI::MPI_C)
  # The C interface only: mpi.h in C++ would otherwise declare Open MPI's old C++ bindings.
  target_compile_definitions(vsopt_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_link_options(vsopt_mpi PRIVATE -Wl,--no-undefined)
  set_target_properties(vsopt_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VSOPT_LIBRARY_DIR}
                        INSTALL_RPATH "$ORIGIN")
  install(TARGETS vsopt_mpi LIBRARY DESTINATION lib)
  target_compile_options(vsopt_mpi PRIVATE ${VSOPT_WARNINGS})
endif()
