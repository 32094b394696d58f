# Vehsim2d: vehicle, roads, tyre contact, equilibrium, RK4 simulation, comfort criteria.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
set(VSOPT_MODEL_SOURCES ${sources} CACHE INTERNAL "Model sources, also built sanitized by tests/")

# No fused multiply-adds anywhere in the model: the SIMD loops (time_loops.cpp, compiled for
# targets with FMA) then round exactly as the scalar code, so a design's results do not depend on
# the CPU or on how many designs ran together (docs/interface.md §9).
set(VSOPT_MODEL_OPTIONS -ffp-contract=off CACHE INTERNAL "Compile options of the model sources")

add_library(vsopt_model STATIC ${sources})
target_include_directories(vsopt_model PUBLIC ${PROJECT_SOURCE_DIR})
# Highway's headers only: the target is chosen by simd_dispatch.cpp, not by libhwy.so.
target_link_libraries(vsopt_model PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus)
target_compile_options(vsopt_model PRIVATE ${VSOPT_WARNINGS} ${VSOPT_MODEL_OPTIONS})
