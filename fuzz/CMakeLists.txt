# libFuzzer targets for the file readers (fuzz/README.md), built only with -DVSOPT_FUZZ=ON and
# Debian's clang (clang-14), in a build of their own: the readers' sources again, instrumented
# for coverage and under ASan and UBSan. The test build makes one in <build>/fuzz-build
# (tests/CMakeLists.txt); CTest runs each target for a bounded time on its committed seed corpus
# (fuzz.<target>).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "vsopt: VSOPT_FUZZ needs clang (libFuzzer): configure a separate build with "
                      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DVSOPT_FUZZ=ON")
endif()
set(VSOPT_FUZZ_SECONDS 20 CACHE STRING "How long CTest runs each fuzz target")
set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -g)

add_library(vsopt_model_fuzz STATIC ${VSOPT_MODEL_SOURCES})
target_include_directories(vsopt_model_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsopt_model_fuzz PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus hwy::hwy)
target_compile_options(vsopt_model_fuzz PRIVATE ${VSOPT_MODEL_OPTIONS} ${fuzz_flags}
                       -fsanitize=fuzzer-no-link)

# The study and suite readers (studies/, without the command line), instrumented the same way;
# the optimisers and results they call are the plain libraries of this build.
set(studies_readers design_rules study study_objective suite targets)
list(TRANSFORM studies_readers PREPEND ${PROJECT_SOURCE_DIR}/studies/)
list(TRANSFORM studies_readers APPEND .cpp)
add_library(vsopt_studies_fuzz STATIC ${studies_readers})
target_link_libraries(vsopt_studies_fuzz PUBLIC vsopt_model_fuzz vsopt_optimisers vsopt_results)
target_compile_options(vsopt_studies_fuzz PRIVATE ${fuzz_flags} -fsanitize=fuzzer-no-link)

# The result-file reader (results/), instrumented: the target edits valid files through HDF5's
# API, so it is our checks on top of HDF5 that it explores, not HDF5's parser.
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
file(GLOB results_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/results/*.cpp)
add_library(vsopt_results_fuzz STATIC ${results_sources})
target_include_directories(vsopt_results_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(vsopt_results_fuzz SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(vsopt_results_fuzz PUBLIC vsopt_model_fuzz vsopt_optimisers
                      ${HDF5_C_LIBRARIES} PRIVATE PkgConfig::NETTLE)
target_compile_definitions(vsopt_results_fuzz PUBLIC ${HDF5_C_DEFINITIONS}
                           PRIVATE VSOPT_VERSION="${PROJECT_VERSION}"
                                   VSOPT_HDF5_LIBRARY="${VSOPT_HDF5_SONAME}")
target_compile_options(vsopt_results_fuzz PRIVATE ${fuzz_flags} -fsanitize=fuzzer-no-link)

include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
set(fuzz_executables)
foreach(entry ${VSOPT_FUZZ_TARGETS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 target)
  list(GET parts 1 library)
  list(GET parts 2 corpus)
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  list(APPEND fuzz_executables fuzz_${target})
  target_link_libraries(fuzz_${target} PRIVATE ${library})
  target_compile_options(fuzz_${target} PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE VSOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
  vsopt_needs_plugins(fuzz_${target})  # the result files' fronts: pagmo's hypervolume
  # A bounded run on a copy of the seed corpus (new inputs go to the copy, not the repository).
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  add_test(NAME fuzz.${target}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   sh -c "rm -rf '${work}' && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}' '${work}' && exec '$<TARGET_FILE:fuzz_${target}>' -max_total_time=${VSOPT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 '${work}'")
  set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 300)
endforeach()
# Every target, for the test suite's build of them (tests/CMakeLists.txt).
add_custom_target(fuzz_all DEPENDS ${fuzz_executables})
