find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)

# Runtime options of the sanitizers, for every test of a CATLAS_SANITIZE build.
set(catlas_test_env "")
if(CATLAS_SANITIZE)
  set(catlas_test_env
    "ASAN_OPTIONS=detect_leaks=1"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# Unit tests: one binary from tests/main.cpp and every tests/<stage>/*.cpp
# (the folders mirror src/), one ctest case per Catch2 test. The tests may
# include the library's private headers (src/).
file(GLOB catlas_test_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
add_executable(catlas_tests ${catlas_test_sources})
target_include_directories(catlas_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(catlas_tests PRIVATE ${catlas_warnings})
target_link_libraries(catlas_tests PRIVATE catlas::catlas Catch2::Catch2)
target_compile_definitions(catlas_tests PRIVATE
  CATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Catch2 tests tagged [case-study] are slow (the paper's case study), and
# so are those tagged [time-limit] (solves cut at their time limit, whose
# timing an instrumented build would distort): each tag is one ctest entry,
# labelled slow, which the sanitizer run leaves out.
catch_discover_tests(catlas_tests TEST_LIST catlas_unit_tests
  TEST_SPEC "~[case-study]~[time-limit]" PROPERTIES LABELS unit)
add_test(NAME loop.case-study COMMAND catlas_tests "[case-study]")
set_tests_properties(loop.case-study PROPERTIES LABELS "unit;slow")
add_test(NAME solver.time-limit COMMAND catlas_tests "[time-limit]")
set_tests_properties(solver.time-limit PROPERTIES LABELS "unit;slow")
if(catlas_test_env)
  # catch_discover_tests cannot pass a list-valued ENVIRONMENT through its
  # PROPERTIES (the list is split into separate arguments), so the discovered
  # tests get it from a second ctest include file, read after Catch2's.
  set(env_file ${CMAKE_CURRENT_BINARY_DIR}/catlas_tests_env.cmake)
  file(WRITE ${env_file}
    "if(catlas_unit_tests)\n"
    "  set_tests_properties(\${catlas_unit_tests} PROPERTIES ENVIRONMENT\n"
    "    \"${catlas_test_env}\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${env_file})
endif()

# CLI golden tests: tests/cli/<name>.case + tests/cli/<name>.out.
file(GLOB catlas_cli_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.case)
foreach(case_file ${catlas_cli_cases})
  get_filename_component(case_name ${case_file} NAME_WE)
  add_test(NAME cli.${case_name}
    COMMAND ${CMAKE_COMMAND}
      -DCATLAS=$<TARGET_FILE:catlas_cli>
      -DCASE=${case_file}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DBINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_case.cmake)
  set_tests_properties(cli.${case_name} PROPERTIES LABELS cli)
  if(catlas_test_env)
    set_tests_properties(cli.${case_name} PROPERTIES
      ENVIRONMENT "${catlas_test_env}")
  endif()
endforeach()

# catlas plan on an infeasible round names the robot that makes it so (the
# output has timings, so a pattern instead of a golden file).
add_test(NAME cli.plan-no-walk-reason
  COMMAND $<TARGET_FILE:catlas_cli> plan tests/cli/data/no-walk.json
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.plan-no-walk-reason PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "status: infeasible\nreason: robot 'A\\.1' starts at 'b', from which no walk is at a state at step K = 1")

# catlas plan with a travel risk: the detour's plan below EPS
# 0.28 (the output has timings, so a pattern).
add_test(NAME cli.plan-travel-risk
  COMMAND $<TARGET_FILE:catlas_cli> plan tests/data/travel/detour.json --alpha 0 --travel-risk 0.1
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.plan-travel-risk PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "status: optimal\nsatisfaction: 0\\.5\nsuccess_probability: 1\ntravel_risk: 0\\.1 [(]met, 3 rounds, [0-9.e-]+ s[)]\n")

# A solver that crashes inside its solves (the test hook of docs/cbc.md)
# fails those solves: plan, run and a sweep cell go on.
add_test(NAME cli.solver-fault
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/solver_fault.sh
    $<TARGET_FILE:catlas_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.solver-fault PROPERTIES LABELS cli)

# A run killed with SIGKILL or Ctrl-C and resumed (catlas run --resume)
# ends with the result of the run never stopped.
add_test(NAME cli.resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.sh
    $<TARGET_FILE:catlas_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.resume PROPERTIES LABELS cli)

# The JSON Schema of scenarios (catlas schema) against the reader: every
# example and every scenario the reader accepts validates, and mutations
# made from the schema are refused by both (tests/schema/check_schema.py,
# with Debian's python3-jsonschema).
# Without the Python module (CATLAS_PYTHON=OFF) Debian's python3: found into
# a cache variable of its own, since a normal variable of the same name (the
# empty one set here) would hide find_program's result.
set(catlas_schema_python "${Python3_EXECUTABLE}")
if(NOT catlas_schema_python)
  find_program(CATLAS_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(catlas_schema_python "${CATLAS_SYSTEM_PYTHON}")
endif()
add_test(NAME schema
  COMMAND ${catlas_schema_python} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py
    $<TARGET_FILE:catlas_cli> ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/schema)
# (Label heavy: the sanitizer run leaves it out; the fuzz targets run the
# reader under the sanitizers.)
set_tests_properties(schema PROPERTIES LABELS "schema;heavy")
if(catlas_test_env)
  set_tests_properties(schema PROPERTIES ENVIRONMENT "${catlas_test_env}")
endif()

# Scenarios without travel uncertainty give the results (plans, result files,
# saved rounds) of the catlas before it, byte for byte with the timings
# removed (tests/baseline/check_baseline.py).
add_test(NAME travel.baseline
  COMMAND ${catlas_schema_python} ${CMAKE_CURRENT_SOURCE_DIR}/baseline/check_baseline.py
    $<TARGET_FILE:catlas_cli> ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/baseline)
# (Label heavy: the sanitizer run leaves it out; the CLI golden tests run
# the same commands under the sanitizers.)
set_tests_properties(travel.baseline PROPERTIES LABELS "cli;heavy")

# File and folder options given as '' (an argument the golden cases cannot
# hold) are refused, naming the option.
add_test(NAME cli.empty-names
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/empty-names.sh
    $<TARGET_FILE:catlas_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.empty-names PROPERTIES LABELS cli)
if(catlas_test_env)
  set_tests_properties(cli.empty-names PROPERTIES
    ENVIRONMENT "${catlas_test_env}")
endif()

# catlas run --save-plans/--report into a folder that holds an input under a
# name they write: refused, the input unchanged (in a temporary folder).
add_test(NAME cli.outputs-over-inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/outputs-over-inputs.sh
    $<TARGET_FILE:catlas_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.outputs-over-inputs PROPERTIES LABELS cli)
if(catlas_test_env)
  set_tests_properties(cli.outputs-over-inputs PROPERTIES
    ENVIRONMENT "${catlas_test_env}")
endif()

# The soak: every shipped example x 20 seeds x repair x risk x weight, with
# short limits: no signal, no internal error, no failed solve, and every
# saved plan re-scored by catlas check (a few minutes; Release only, labelled
# slow so that the sanitizer run leaves it out).
if(NOT CATLAS_SANITIZE)
  add_test(NAME soak
    COMMAND ${catlas_schema_python} ${CMAKE_CURRENT_SOURCE_DIR}/soak/soak.py
      $<TARGET_FILE:catlas_cli> ${PROJECT_SOURCE_DIR}
      ${CMAKE_CURRENT_BINARY_DIR}/soak 2)
  set_tests_properties(soak PROPERTIES LABELS "soak;slow" TIMEOUT 1800)
endif()

# Every Catch2 case is a ctest entry: a name CMake cannot hold in a list
# would make catch_discover_tests drop the cases after it silently.
add_test(NAME test-discovery
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-test-discovery.sh
    ${PROJECT_BINARY_DIR} $<TARGET_FILE:catlas_tests>)
set_tests_properties(test-discovery PROPERTIES LABELS format)

# clang-format check of include/ src/ apps/ tests/ (skipped without clang-format).
add_test(NAME format
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format PROPERTIES LABELS format SKIP_RETURN_CODE 77)

# The layering of docs/architecture.md: no stage includes a higher one.
add_test(NAME architecture
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-architecture.sh)
set_tests_properties(architecture PROPERTIES LABELS format)

# Install the build into a temporary prefix and build tests/install/ against
# it. Not in a sanitizer build: the consumer would need the sanitizer flags.
if(NOT CATLAS_SANITIZE)
  set(install_python_args "")
  if(TARGET catlas_python)
    set(install_python_args
      -DPYTHON=${Python3_EXECUTABLE}
      -DPYTHON_SITE_DIR=${CATLAS_PYTHON_INSTALL_DIR}
      -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/tiny-line.json)
  endif()
  add_test(NAME install
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX=${CMAKE_CXX_COMPILER}
      ${install_python_args}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
  set_tests_properties(install PROPERTIES LABELS install)
endif()

# The Slurm scripts (scripts/slurm/) on a one-node Slurm cluster that the test
# starts and stops itself (tests/cluster/run_cluster_test.sh; needs root and
# the Slurm and munge packages of scripts/setup.sh, fails without them). Not
# in a sanitizer build: it tests the scripts, the binary is the Release one.
if(NOT CATLAS_SANITIZE)
  add_test(NAME cluster
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/run_cluster_test.sh
      $<TARGET_FILE:catlas_cli>)
  set_tests_properties(cluster PROPERTIES LABELS cluster TIMEOUT 600)
endif()

# scripts/slurm/submit.sh refuses bad arguments before anything is queued
# (a stand-in sbatch, no cluster needed).
add_test(NAME slurm.submit-refusals
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/submit_refusals.sh
    $<TARGET_FILE:catlas_cli>)
set_tests_properties(slurm.submit-refusals PROPERTIES LABELS cli)

# The Python module's pytest suite (tests/python/, one ctest entry per file,
# label python), run by the interpreter the module was built for, with the
# module from the build tree (PYTHONPATH=<build>/python).
if(TARGET catlas_python)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
    RESULT_VARIABLE python_test_modules OUTPUT_QUIET ERROR_QUIET)
  if(NOT python_test_modules STREQUAL "0")
    message(FATAL_ERROR "catlas: the Python tests need numpy and pytest for "
                        "${Python3_EXECUTABLE} (bash scripts/setup.sh)")
  endif()
  set(python_test_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg"
    "CATLAS_CLI=$<TARGET_FILE:catlas_cli>"
    "CATLAS_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    # test_pip_install.py: this build (installed into a prefix) and the
    # folder it keeps between runs (the extension's CMake build, a venv);
    # test_typing.py: mypy's cache.
    "CATLAS_BUILD_TREE=${PROJECT_BINARY_DIR}"
    "CATLAS_PIP_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/pip-install"
    "CATLAS_MYPY_CACHE=${CMAKE_CURRENT_BINARY_DIR}/mypy-cache")
  if(CATLAS_SANITIZE)
    # The interpreter is not instrumented: the sanitizer runtime must come
    # first (LD_PRELOAD), and libstdc++ with it, or ASan cannot intercept
    # C++ exceptions thrown in the module. PYTHONMALLOC=malloc lets LSan see
    # (and scan) every Python object; Python's own blocks that are
    # unreachable at exit are no leak of catlas: conftest.py runs the leak
    # check at the end of each file and fails on leaks allocated through
    # the module (leak_check_at_exit=0 skips the check at exit).
    foreach(runtime libasan.so libstdc++.so)
      execute_process(
        COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
        OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
      get_filename_component(path "${path}" REALPATH)
      if(NOT EXISTS "${path}")
        message(FATAL_ERROR "catlas: cannot find ${runtime} for the Python "
                            "tests of the sanitizer build")
      endif()
      list(APPEND python_preload "${path}")
    endforeach()
    list(JOIN python_preload " " python_preload)
    list(APPEND python_test_env
      "LD_PRELOAD=${python_preload}"
      "PYTHONMALLOC=malloc"
      "CATLAS_LEAK_CHECK=1"
      "ASAN_OPTIONS=detect_leaks=1:leak_check_at_exit=0"
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
      "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
  file(GLOB catlas_python_tests CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${catlas_python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${test_file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${test_name} PROPERTIES
      LABELS python ENVIRONMENT "${python_test_env}")
  endforeach()
endif()
