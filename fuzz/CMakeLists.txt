# libFuzzer targets for the file readers (fuzz/README.md), built only with -DVSOPT_FUZZ=ON and
# Debian's clang (clang-14): the model sources again, instrumented for coverage and under ASan and
# UBSan, so that the normal build and CI are not slowed. CTest runs each target for a bounded
# time on its committed seed corpus (fuzz.<target>).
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

foreach(target toml_reader vehicle_file)
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  target_link_libraries(fuzz_${target} PRIVATE vsopt_model_fuzz)
  target_compile_options(fuzz_${target} PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
endforeach()

# A bounded run on a copy of the seed corpus (new inputs go to the copy, not the repository).
foreach(target toml_reader vehicle_file)
  string(REPLACE "_file" "" corpus ${target})
  string(REPLACE "_reader" "" corpus ${corpus})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  add_test(NAME fuzz.${target}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   sh -c "rm -rf '${work}' && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}' '${work}' && exec '$<TARGET_FILE:fuzz_${target}>' -max_total_time=${VSOPT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 '${work}'")
  set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 300)
endforeach()
