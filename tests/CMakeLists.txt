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

# Unit tests: one binary from every tests/*.cpp, one ctest case per Catch2 test.
file(GLOB catlas_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(catlas_tests ${catlas_test_sources})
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

# clang-format check of include/ src/ apps/ tests/ (skipped without clang-format).
add_test(NAME format
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format PROPERTIES LABELS format SKIP_RETURN_CODE 77)

# Install the build into a temporary prefix and build tests/install/ against
# it. Not in a sanitizer build: the consumer would need the sanitizer flags.
if(NOT CATLAS_SANITIZE)
  add_test(NAME install
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
  set_tests_properties(install PROPERTIES LABELS install)
endif()
