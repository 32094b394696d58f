# The objective and optimiser interfaces, the counting harness, LFOPC, Dynamic-Q, the library
# adapters (NLopt, Ipopt, Ceres, pagmo2) and the analytic test problems. Knows nothing of vehicles.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
set(VSOPT_OPTIMISER_SOURCES ${sources} CACHE INTERNAL
    "Optimiser sources, also built sanitized by tests/")
add_library(vsopt_optimisers STATIC ${sources})
target_include_directories(vsopt_optimisers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_optimisers PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE NLopt::nlopt_cxx PkgConfig::IPOPT Ceres::ceres Pagmo::pagmo)
target_compile_options(vsopt_optimisers PRIVATE ${VSOPT_WARNINGS})
