# Google Benchmark programs for the kernels (bench/README.md has the figures and the machine).
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(sources)
  add_executable(vsopt_bench ${sources})
  target_link_libraries(vsopt_bench PRIVATE vsopt_studies benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(vsopt_bench PRIVATE ${VSOPT_WARNINGS})
  target_compile_definitions(vsopt_bench PRIVATE VSOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(vsopt_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
