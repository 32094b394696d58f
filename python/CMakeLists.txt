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
