# Study files become Objectives over the model; the suite runner; the vsopt command line.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
add_library(vsopt_studies STATIC ${sources})
target_include_directories(vsopt_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_studies PUBLIC vsopt_model vsopt_optimisers vsopt_results
                      CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
# The commit of the source tree, recorded in every result file: found at every build, not only at
# configure time (cmake/GitCommit.cmake).
set(git_commit_source ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(vsopt_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUTPUT=${git_commit_source} -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
                  BYPRODUCTS ${git_commit_source}
                  COMMENT "Recording the git commit" VERBATIM)
target_sources(vsopt_studies PRIVATE ${git_commit_source})
add_dependencies(vsopt_studies vsopt_git_commit)
target_compile_definitions(vsopt_studies PRIVATE VSOPT_VERSION="${PROJECT_VERSION}"
                           VSOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VSOPT_PYTHON="${VSOPT_PYTHON_RUNTIME}"
                           VSOPT_PYTHON_BUILD_DIR="${PROJECT_BINARY_DIR}/python"
                           VSOPT_PYTHON_SOURCE_DIR="${PROJECT_SOURCE_DIR}/python")
target_compile_options(vsopt_studies PRIVATE ${VSOPT_WARNINGS})
if(VSOPT_HAVE_MPI)
  # optimise --mpi opens libvsopt_mpi.so (optimisers/mpi/mpi_plugin.hpp); nothing links Open MPI.
  target_compile_definitions(vsopt_studies PRIVATE VSOPT_HAVE_MPI=1)
endif()

add_executable(vsopt cli/main.cpp)
target_link_libraries(vsopt PRIVATE vsopt_studies)
# `vsopt report --html` and `python:` optimisers run the Python package from <build>/python.
add_dependencies(vsopt vsopt_python vsopt_core)
target_compile_options(vsopt PRIVATE ${VSOPT_WARNINGS})
vsopt_needs_plugins(vsopt)
# The binary sits at the top of the build tree: `build/vsopt`; installed, it finds
# libvsopt_optimisers.so (and so the plug-ins) in <prefix>/lib.
set_target_properties(vsopt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS vsopt RUNTIME DESTINATION bin)
