# The Python package vsopt (docs/interface.md §13). Its pure-Python modules (python/vsopt/*.py:
# result files, statistics, plots, the HTML report) are copied into <build>/python/vsopt at every
# build, so that PYTHONPATH=<build>/python finds them beside the compiled binding, and
# `vsopt report --html` runs them from there.

# Debian's interpreter, where setup.sh installs h5py, numpy, pandas, scipy and matplotlib (the
# first python3 on PATH may be another one without them).
find_program(VSOPT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VSOPT_PYTHON)
  find_program(VSOPT_PYTHON python3)
endif()
if(VSOPT_PYTHON)
  set(VSOPT_PYTHON_RUNTIME "${VSOPT_PYTHON}" PARENT_SCOPE)
else()
  # Not installed at configure time: vsopt report --html then names the packages to install.
  set(VSOPT_PYTHON_RUNTIME "/usr/bin/python3" PARENT_SCOPE)
endif()

file(GLOB_RECURSE package_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vsopt/*.py")
set(package_outputs)
foreach(source ${package_sources})
  file(RELATIVE_PATH relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
  set(output ${PROJECT_BINARY_DIR}/python/${relative})
  add_custom_command(OUTPUT ${output}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${output}
                     DEPENDS ${source} VERBATIM)
  list(APPEND package_outputs ${output})
endforeach()
add_custom_target(vsopt_python ALL DEPENDS ${package_outputs})

# The compiled part, vsopt._core (python/core/module.cpp), built with Debian's pybind11 for
# Debian's interpreter and placed at <build>/python/vsopt/ beside the pure-Python modules.
set(Python_EXECUTABLE "${VSOPT_PYTHON_RUNTIME}")
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
vsopt_require(Python_FOUND python3-dev "Python's headers")
find_package(pybind11 CONFIG QUIET)
vsopt_require(pybind11_FOUND "pybind11-dev python3-pybind11" "pybind11")
# NO_EXTRAS: no link-time optimisation or stripping (a plain Release object, linked like the rest).
pybind11_add_module(vsopt_core MODULE NO_EXTRAS core/module.cpp)
target_link_libraries(vsopt_core PRIVATE vsopt_studies)
target_compile_options(vsopt_core PRIVATE ${VSOPT_WARNINGS})
set_target_properties(vsopt_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/vsopt)
add_dependencies(vsopt_core vsopt_python)
vsopt_needs_plugins(vsopt_core)

# An install into a prefix (cmake --install build --prefix P): the vsopt executable in P/bin, the
# package (pure Python and _core) in P/lib/python3/dist-packages/vsopt, Debian's own layout, so
# that PYTHONPATH=P/lib/python3/dist-packages finds it.
set(VSOPT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the Python package, below the prefix")
install(DIRECTORY vsopt DESTINATION ${VSOPT_PYTHON_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(TARGETS vsopt_core LIBRARY DESTINATION ${VSOPT_PYTHON_INSTALL_DIR}/vsopt)
# _core finds libvsopt_optimisers.so (and so the plug-ins) in <prefix>/lib, relative to itself so
# that any --prefix works.
file(RELATIVE_PATH core_to_lib /prefix/${VSOPT_PYTHON_INSTALL_DIR}/vsopt /prefix/lib)
set_target_properties(vsopt_core PROPERTIES INSTALL_RPATH "$ORIGIN/${core_to_lib}")
