# Vehsim2d: vehicle, roads, tyre contact, equilibrium, RK4 simulation, comfort criteria.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
set(VSOPT_MODEL_SOURCES ${sources} CACHE INTERNAL "Model sources, also built sanitized by tests/")

add_library(vsopt_model STATIC ${sources})
target_include_directories(vsopt_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_model PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus)
target_compile_options(vsopt_model PRIVATE ${VSOPT_WARNINGS})
