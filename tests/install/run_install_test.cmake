# The `install` test (cmake -P, from ctest): installs the build into a fresh
# prefix, configures and builds the consumer project tests/install/ against
# it with find_package(catlas), and runs the consumer.
#
# Inputs (-D): BUILD_DIR (the catlas build), CONSUMER_DIR (tests/install),
# WORK_DIR (scratch, wiped), GENERATOR, CXX (the compiler of the build).
# With the Python module built, also PYTHON (its interpreter), PYTHON_SITE_DIR
# (where it is installed, relative to the prefix) and EXAMPLE (a scenario
# file): the installed module must import from there and plan.

foreach(var BUILD_DIR CONSUMER_DIR WORK_DIR GENERATOR CXX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(run step)
  execute_process(COMMAND ${ARGN}
    OUTPUT_VARIABLE out ERROR_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "install test: ${step} failed (${rc}):\n${out}")
  endif()
  message(STATUS "install test: ${step}: ok")
endfunction()

run("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}"
    --prefix "${prefix}")
foreach(f include/catlas/environment.hpp bin/catlas)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install test: ${prefix}/${f} was not installed")
  endif()
endforeach()

# Only the fresh prefix may provide catlas: no package registry, no system
# prefixes ahead of it.
run("configure consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}"
    -B "${consumer_build}" -G "${GENERATOR}"
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(STRINGS "${consumer_build}/CMakeCache.txt" catlas_dir
     REGEX "^catlas_DIR:")
string(FIND "${catlas_dir}" "${prefix}/" at)
if(NOT at GREATER -1)
  message(FATAL_ERROR "install test: the consumer found catlas elsewhere "
                      "(${catlas_dir}), not in ${prefix}")
endif()
run("build consumer" "${CMAKE_COMMAND}" --build "${consumer_build}")
run("run consumer" "${consumer_build}/consumer")

if(DEFINED PYTHON)
  set(site "${prefix}/${PYTHON_SITE_DIR}")
  if(NOT EXISTS "${site}/catlas/__init__.py")
    message(FATAL_ERROR "install test: the Python package was not installed "
                        "into ${site}/catlas")
  endif()
  run("import the installed Python module" "${CMAKE_COMMAND}" -E env
      "PYTHONPATH=${site}" "${PYTHON}" -c
      "import catlas, sys; assert catlas.__file__.startswith(sys.argv[1]), catlas.__file__; r = catlas.plan(catlas.Scenario.load(sys.argv[2])); assert r.satisfaction == 1, r"
      "${site}/" "${EXAMPLE}")
endif()
