# The HDF5 schema in one place: writers, reader, merge, compare and report.
vsopt_sources(sources ${CMAKE_CURRENT_SOURCE_DIR})
if(NOT sources)
  add_library(vsopt_results INTERFACE)
  target_link_libraries(vsopt_results INTERFACE vsopt_model vsopt_optimisers)
  return()
endif()
add_library(vsopt_results STATIC ${sources})
target_include_directories(vsopt_results PUBLIC ${PROJECT_SOURCE_DIR})
# HDF5's headers are public so that tests can check the layout with the raw C API (they link
# HDF5 themselves); the library is not linked but opened on first use (hdf5_api.hpp).
target_include_directories(vsopt_results SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(vsopt_results PUBLIC vsopt_model vsopt_optimisers PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(vsopt_results PRIVATE VSOPT_HDF5_LIBRARY="${VSOPT_HDF5_SONAME}")
# SHA-256 of a run's input files (provenance.cpp): Debian's nettle (nettle-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
target_link_libraries(vsopt_results PRIVATE PkgConfig::NETTLE)
target_compile_definitions(vsopt_results PUBLIC ${HDF5_C_DEFINITIONS}
                           PRIVATE VSOPT_VERSION="${PROJECT_VERSION}")
target_compile_options(vsopt_results PRIVATE ${VSOPT_WARNINGS})
