# The libFuzzer targets, one per file reader (fuzz/README.md): name:library:corpus, where library
# is the instrumented library the target reads with and corpus its seed folder fuzz/corpus/<corpus>.
# Read by fuzz/CMakeLists.txt (the clang build that makes them) and by tests/CMakeLists.txt (the
# test suite's fuzz.<name> entries, which run them).
set(VSOPT_FUZZ_TARGETS
    toml_reader:vsopt_model_fuzz:toml
    vehicle_file:vsopt_model_fuzz:vehicle
    road_table:vsopt_model_fuzz:road_table
    study_file:vsopt_studies_fuzz:study
    suite_file:vsopt_studies_fuzz:suite
    result_file:vsopt_results_fuzz:result)
