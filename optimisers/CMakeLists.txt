# The objective and optimiser interfaces, the counting harness, LFOPC, Dynamic-Q, the library
# adapters (NLopt, Ipopt, Ceres, pagmo2) and the analytic test problems. Knows nothing of vehicles.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
list(FILTER sources EXCLUDE REGEX "/mpi/")  # vsopt_mpi below, only with MPI
set(VSOPT_OPTIMISER_SOURCES ${sources} CACHE INTERNAL
    "Optimiser sources, also built sanitized by tests/")
add_library(vsopt_optimisers STATIC ${sources})
target_include_directories(vsopt_optimisers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_optimisers PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE NLopt::nlopt_cxx PkgConfig::IPOPT Ceres::ceres Pagmo::pagmo)
target_compile_options(vsopt_optimisers PRIVATE ${VSOPT_WARNINGS})

# One optimisation over MPI ranks (mpi/): a library of its own, so that only what uses it links
# Open MPI.
if(VSOPT_HAVE_MPI)
  add_library(vsopt_mpi STATIC mpi/mpi_evaluator.cpp)
  target_link_libraries(vsopt_mpi PUBLIC vsopt_optimisers PRIVATE MPI::MPI_C)
  # The C interface only: mpi.h in C++ would otherwise declare Open MPI's old C++ bindings.
  target_compile_definitions(vsopt_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_compile_options(vsopt_mpi PRIVATE ${VSOPT_WARNINGS})
endif()
