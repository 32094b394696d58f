# Study files become Objectives over the model; the suite runner; the vsopt command line.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
add_library(vsopt_studies STATIC ${sources})
target_include_directories(vsopt_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_studies PUBLIC vsopt_model vsopt_optimisers vsopt_results
                      CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
# The commit the build was configured from, recorded in every result file.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE VSOPT_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT VSOPT_GIT_COMMIT)
  set(VSOPT_GIT_COMMIT unknown)
endif()
target_compile_definitions(vsopt_studies PRIVATE VSOPT_VERSION="${PROJECT_VERSION}"
                           VSOPT_GIT_COMMIT="${VSOPT_GIT_COMMIT}"
                           VSOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(vsopt_studies PRIVATE ${VSOPT_WARNINGS})

add_executable(vsopt cli/main.cpp)
target_link_libraries(vsopt PRIVATE vsopt_studies)
target_compile_options(vsopt PRIVATE ${VSOPT_WARNINGS})
# The binary sits at the top of the build tree: `build/vsopt`.
set_target_properties(vsopt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
