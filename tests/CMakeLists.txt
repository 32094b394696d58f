# One GoogleTest executable per folder (tests/<folder>/*_test.cpp), each test registered with CTest.
include(GoogleTest)

# vsopt_test_executable(folder libraries... [PROPERTIES key value...]): PROPERTIES on every test.
function(vsopt_test_executable folder)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PROPERTIES")
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  if(NOT sources)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gmock
                        GTest::gtest_main)
  target_compile_options(${target} PRIVATE ${VSOPT_WARNINGS})
  target_compile_definitions(${target} PRIVATE VSOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VSOPT_BINARY="$<TARGET_FILE:vsopt>")
  vsopt_needs_plugins(${target})
  set(properties)
  if(arg_PROPERTIES)
    set(properties PROPERTIES ${arg_PROPERTIES})
  endif()
  gtest_discover_tests(${target} TEST_PREFIX "${folder}." DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} ${properties})
endfunction()

vsopt_test_executable(model vsopt_model)
# The problem table's cases (optimisers/ProblemTable) leave their rows in problem_table_rows/,
# from which docs.optimiser_tables checks the tables of optimisers/README.md.
set(VSOPT_TABLE_ROWS ${CMAKE_CURRENT_BINARY_DIR}/problem_table_rows)
vsopt_test_executable(optimisers vsopt_optimisers PROPERTIES
                      ENVIRONMENT "VSOPT_TABLE_ROWS=${VSOPT_TABLE_ROWS}"
                      FIXTURES_SETUP optimiser_table_rows)
# pagmo2 directly: its zdt and hypervolume are the independent references of zdt_test.cpp; and the
# plug-ins whose classes the tests use (PagmoOptimiser) rather than only through the registry.
target_link_libraries(test_optimisers PRIVATE Pagmo::pagmo vsopt_pagmo)
vsopt_test_executable(results vsopt_results)
# The raw C API: the layout checked independently of results/ (which opens HDF5 itself).
target_link_libraries(test_results PRIVATE ${HDF5_C_LIBRARIES})
vsopt_test_executable(studies vsopt_studies)
vsopt_test_executable(cli vsopt_studies)
if(TARGET test_cli)
  add_dependencies(test_cli vsopt)
endif()

# The model and the optimiser tests once more under AddressSanitizer and UndefinedBehaviorSanitizer,
# one CTest entry each, built from the same sources (the libraries they call, NLopt, Ipopt and
# Ceres, are Debian's, not instrumented).
set(VSOPT_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
function(vsopt_sanitized_tests folder library_sources)
  file(GLOB tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  if(NOT tests)
    return()
  endif()
  set(target test_${folder}_sanitized)
  add_executable(${target} ${library_sources} ${tests})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_options(${target} PRIVATE ${VSOPT_WARNINGS} ${VSOPT_SANITIZE} -O1)
  target_link_options(${target} PRIVATE ${VSOPT_SANITIZE})
  target_compile_definitions(${target} PRIVATE VSOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VSOPT_SANITIZED=1)
  add_test(NAME ${folder}_sanitized COMMAND ${target} --gtest_brief=1
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
if(VSOPT_SANITIZED_MODEL_TESTS)
  vsopt_sanitized_tests(model "${VSOPT_MODEL_SOURCES}" Eigen3::Eigen tomlplusplus::tomlplusplus)
  target_compile_options(test_model_sanitized PRIVATE ${VSOPT_MODEL_OPTIONS})
endif()
if(VSOPT_SANITIZED_OPTIMISER_TESTS)
  vsopt_sanitized_tests(optimisers "${VSOPT_OPTIMISER_SOURCES}" Eigen3::Eigen Threads::Threads
                        NLopt::nlopt_cxx PkgConfig::IPOPT Ceres::ceres Pagmo::pagmo
                        vsopt_library_versions ${CMAKE_DL_LIBS})
  # Not the pagmo adapter's tests: pagmo's algorithms hold Eigen vectors that libpagmo (not
  # instrumented) allocates and the destructors inlined into this -O1 ASan build free, which ASan
  # reports as a heap-buffer-overflow in pagmo::cmaes::~cmaes() (Eigen's aligned free reads the
  # word before the block). The uninstrumented build runs them (optimisers.Pagmo*).
  set_tests_properties(optimisers_sanitized PROPERTIES
                       ENVIRONMENT "GTEST_FILTER=-*Pagmo*:*pagmo*")
endif()

# The regression gate on counts and optima: the CI suite against the committed baseline.
add_test(NAME cli.ci_regression_gate
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/ci_regression_gate.sh $<TARGET_FILE:vsopt>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ci_regression_gate)
# The pagmo: family's suite against its baseline, the same way.
add_test(NAME cli.pagmo_regression_gate
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/ci_regression_gate.sh $<TARGET_FILE:vsopt>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pagmo_regression_gate
                 bench/suites/pagmo.toml results/reference/pagmo.h5)

# The Slurm array script of bench/cluster/, run as two array tasks without Slurm.
add_test(NAME cli.cluster_array_script
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cluster_script_test.sh $<TARGET_FILE:vsopt>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cluster_array_script)

# The same recipe (bench/cluster/submit.sh) under a real single-node Slurm that the test starts as
# root (munged, slurmctld, slurmd), with a failed, a cancelled and a requeued task; skipped (exit
# 77, with the reason) where the daemons cannot start.
add_test(NAME cli.slurm_cluster
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_cluster_test.sh $<TARGET_FILE:vsopt>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.slurm_cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# One optimisation over MPI ranks (vsopt optimise --mpi): mpirun with 2 and 3 ranks against the
# serial run, a rank killed midway, mpirun without --mpi; skipped (exit 77, with the reason)
# where vsopt was built without MPI.
add_test(NAME cli.mpi_optimise
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_optimise_test.sh $<TARGET_FILE:vsopt>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_optimise ${VSOPT_HAVE_MPI}
                 ${VSOPT_PYTHON})
set_tests_properties(cli.mpi_optimise PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# The same over the tasks of one Slurm job (bench/cluster/optimise_mpi.sbatch, srun --mpi=pmix)
# under the real single-node Slurm of cli.slurm_cluster; skipped (exit 77) where it cannot start.
add_test(NAME cli.slurm_mpi
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_mpi_test.sh $<TARGET_FILE:vsopt>
                 ${PROJECT_SOURCE_DIR} ${VSOPT_HAVE_MPI} ${VSOPT_PYTHON})
set_tests_properties(cli.slurm_mpi PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The notebooks (notebooks/*.ipynb), executed headless in quick mode with this build's vsopt, each
# from an empty work folder; a failing cell (a failed command or one of their checks of the
# thesis's findings) fails the test. Debian's Python (VSOPT_PYTHON, python/CMakeLists.txt), where
# setup.sh installs h5py and nbclient.
if(NOT VSOPT_PYTHON)
  message(FATAL_ERROR "vsopt: the tests need python3; install it with: apt-get install python3 "
                      "(or run ./setup.sh, which installs everything)")
endif()
# The repository documents itself (docs/): every citation of docs/<page>.md and of
# docs/interface.md §N resolves, the links in docs/ and the README resolve, and no tracked file cites
# the design material outside the repository.
add_test(NAME docs.citations
         COMMAND ${VSOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py ${PROJECT_SOURCE_DIR})

# The hand-written option tables of docs/command_line.md against the build's own listings.
add_test(NAME docs.option_tables
         COMMAND ${VSOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_option_tables.py
                 $<TARGET_FILE:vsopt> ${PROJECT_SOURCE_DIR})

# The problem tables of optimisers/README.md are those tests/optimisers/problem_tables.py makes
# from this build's problem-table rows (after the optimisers.* tests, which write them).
add_test(NAME docs.optimiser_tables
         COMMAND ${VSOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/optimisers/problem_tables.py
                 --rows ${VSOPT_TABLE_ROWS} --newer-than $<TARGET_FILE:test_optimisers>
                 --check ${PROJECT_SOURCE_DIR}/optimisers/README.md)
set_tests_properties(docs.optimiser_tables PROPERTIES FIXTURES_REQUIRED optimiser_table_rows)

# The corpus of hostile inputs (tests/hostile/<class>/<case>/, tests/hostile/README.md): each case
# is run through the built vsopt and must be refused with its exit status and one line on stderr
# naming its file and key. One CTest entry per class.
file(GLOB hostile_classes LIST_DIRECTORIES true CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/hostile/*")
foreach(dir ${hostile_classes})
  if(IS_DIRECTORY ${dir})
    get_filename_component(class ${dir} NAME)
    add_test(NAME hostile.${class}
             COMMAND ${VSOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_corpus.py
                     $<TARGET_FILE:vsopt> ${PROJECT_SOURCE_DIR} --class ${class})
    # A hung case fails after 20 s inside the runner; this bounds the runner itself.
    set_tests_properties(hostile.${class} PROPERTIES TIMEOUT 900)
  endif()
endforeach()

file(GLOB notebooks CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/notebooks/*.ipynb")
foreach(notebook ${notebooks})
  get_filename_component(name ${notebook} NAME_WE)
  add_test(NAME notebooks.${name}
           COMMAND ${VSOPT_PYTHON} ${PROJECT_SOURCE_DIR}/notebooks/run_notebooks.py --quick
                   --out ${CMAKE_CURRENT_BINARY_DIR}/notebooks
                   --work ${CMAKE_CURRENT_BINARY_DIR}/notebook_work/${name} --fresh ${notebook})
  set_tests_properties(notebooks.${name} PROPERTIES
                       ENVIRONMENT "VSOPT_BIN=$<TARGET_FILE:vsopt>" TIMEOUT 900)
endforeach()

# The Python package's tests (tests/python/test_*.py, pytest), one CTest entry per file, under
# Debian's python3 with the build tree's package (<build>/python) and this build's vsopt. What a
# test keeps (the browser test's screenshot) goes to <build>/tests/python/<name>/.
file(GLOB python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py")
foreach(python_test ${python_tests})
  get_filename_component(name ${python_test} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME python.${name}
           COMMAND ${VSOPT_PYTHON} -m pytest -q -p no:cacheprovider ${python_test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;VSOPT_BIN=$<TARGET_FILE:vsopt>;VSOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR};VSOPT_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/python/${name}")
endforeach()

# The libFuzzer targets of the file readers (fuzz/), run for a bounded time by the test suite:
# Debian's clang builds them in a build of their own, <build>/fuzz-build (the readers compiled
# again with coverage instrumentation, ASan and UBSan), at every build of this one, and each
# fuzz.<target> runs its target's own CTest entry there (VSOPT_FUZZ_SECONDS on a copy of its seed
# corpus). Where clang-14 or its libFuzzer runtime (libclang-rt-14-dev) is missing, one entry says
# so and is skipped.
set(VSOPT_FUZZ_SECONDS 20 CACHE STRING "How long the test suite runs each fuzz target (seconds)")
find_program(VSOPT_FUZZ_CXX clang++-14)
find_program(VSOPT_FUZZ_CC clang-14)
file(GLOB VSOPT_LIBFUZZER /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
if(VSOPT_FUZZ_CXX AND VSOPT_FUZZ_CC AND VSOPT_LIBFUZZER AND NOT VSOPT_FUZZ)
  include(ExternalProject)
  set(fuzz_build ${PROJECT_BINARY_DIR}/fuzz-build)
  set(fuzz_launchers)
  if(CMAKE_CXX_COMPILER_LAUNCHER)
    list(APPEND fuzz_launchers -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
         -DCMAKE_C_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
  endif()
  # Under make, $(MAKE) shares this build's job slots (-j); other generators build it themselves.
  if(CMAKE_GENERATOR MATCHES "Make")
    set(fuzz_build_command $(MAKE) fuzz_all)
  else()
    set(fuzz_build_command ${CMAKE_COMMAND} --build ${fuzz_build} --target fuzz_all)
  endif()
  ExternalProject_Add(vsopt_fuzz_build
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${fuzz_build}
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=${VSOPT_FUZZ_CC}
               -DCMAKE_CXX_COMPILER=${VSOPT_FUZZ_CXX} -DVSOPT_FUZZ=ON -DVSOPT_BUILD_TESTS=OFF
               -DVSOPT_BUILD_BENCH=OFF -DVSOPT_MPI=OFF -DVSOPT_FUZZ_SECONDS=${VSOPT_FUZZ_SECONDS}
               ${fuzz_launchers}
    # Only the fuzz targets and what they link.
    BUILD_COMMAND ${fuzz_build_command}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
  foreach(entry ${VSOPT_FUZZ_TARGETS})
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 target)
    # --no-tests=error: a target missing from the fuzz build fails here rather than passing.
    add_test(NAME fuzz.${target}
             COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${fuzz_build} -R "^fuzz\\.${target}$"
                     --no-tests=error --output-on-failure)
    set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 600 LABELS fuzz)
  endforeach()
elseif(NOT VSOPT_FUZZ)
  add_test(NAME fuzz.not_built
           COMMAND sh -c "echo 'fuzz: skipped: the fuzz targets need clang-14 and its libFuzzer runtime (apt-get install clang-14 libclang-rt-14-dev; ./setup.sh installs them)'; exit 77")
  set_tests_properties(fuzz.not_built PROPERTIES SKIP_RETURN_CODE 77)
endif()
