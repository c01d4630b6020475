# Runs one CLI golden case (cmake -P, from ctest).
#
# tests/cli/<name>.case:
#   # comment lines and blank lines are ignored
#   args: validate examples/planetary.json   (shell-like quoting; paths
#                                             relative to the source dir)
#   exit: 0
#   files: out/a.svg out/b.html   (optional: files the command must write;
#                                  removed before the run, their folders
#                                  created)
# tests/cli/<name>.out: the expected stdout, then, if anything was written to
# stderr, a line "--- stderr ---" and the expected stderr.
#
# The binary runs in the source dir, so outputs hold relative paths; any
# absolute source or build path left is replaced by <src> / <build>.
# With CATLAS_UPDATE_GOLDEN=1 in the environment the .out file is (re)written
# from the actual output; the exit code must still match.
#
# Inputs (-D): CATLAS (the binary), CASE (the .case file), SOURCE_DIR,
# BINARY_DIR, WORK_DIR (where the actual output is kept on failure).

foreach(var CATLAS CASE SOURCE_DIR BINARY_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_case.cmake: -D${var}=... is required")
  endif()
endforeach()

get_filename_component(name "${CASE}" NAME_WE)
get_filename_component(case_dir "${CASE}" DIRECTORY)
set(golden "${case_dir}/${name}.out")

# Read the case.
file(STRINGS "${CASE}" lines)
set(args_text "")
set(expected_exit "")
set(expected_files "")
foreach(line IN LISTS lines)
  if(line MATCHES "^args:(.*)$")
    string(STRIP "${CMAKE_MATCH_1}" args_text)
  elseif(line MATCHES "^exit: *([0-9]+) *$")
    set(expected_exit "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^files:(.*)$")
    separate_arguments(expected_files UNIX_COMMAND "${CMAKE_MATCH_1}")
  elseif(NOT line MATCHES "^ *(#.*)?$")
    message(FATAL_ERROR "${CASE}: unexpected line '${line}' "
                        "(expected 'args: ...', 'exit: N', 'files: ...' or a # comment)")
  endif()
endforeach()
if(expected_exit STREQUAL "")
  message(FATAL_ERROR "${CASE}: missing 'exit: N' line")
endif()
separate_arguments(args UNIX_COMMAND "${args_text}")
foreach(f IN LISTS expected_files)
  file(REMOVE "${SOURCE_DIR}/${f}")
  get_filename_component(folder "${SOURCE_DIR}/${f}" DIRECTORY)
  file(MAKE_DIRECTORY "${folder}")
endforeach()

# Run it.
execute_process(
  COMMAND "${CATLAS}" ${args}
  WORKING_DIRECTORY "${SOURCE_DIR}"
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  RESULT_VARIABLE rc)

set(actual "${out}")
if(NOT err STREQUAL "")
  string(APPEND actual "--- stderr ---\n${err}")
endif()
string(REPLACE "\r" "" actual "${actual}")
string(REPLACE "${BINARY_DIR}" "<build>" actual "${actual}")
string(REPLACE "${SOURCE_DIR}/" "" actual "${actual}")
string(REPLACE "${SOURCE_DIR}" "<src>" actual "${actual}")

set(command_text "catlas ${args_text}")
# message(FATAL_ERROR) reflows its text, so outputs and diffs are printed
# verbatim first (message without a mode goes to stderr as is).
if(NOT rc STREQUAL expected_exit)
  message("output:\n${actual}")
  message(FATAL_ERROR "${name}: `${command_text}` exited with '${rc}', "
                      "expected ${expected_exit}")
endif()

foreach(f IN LISTS expected_files)
  if(NOT EXISTS "${SOURCE_DIR}/${f}")
    message("output:\n${actual}")
    message(FATAL_ERROR "${name}: `${command_text}` did not write ${f}")
  endif()
endforeach()

if("$ENV{CATLAS_UPDATE_GOLDEN}" STREQUAL "1")
  file(WRITE "${golden}" "${actual}")
  message(STATUS "${name}: wrote ${golden}")
  return()
endif()

if(NOT EXISTS "${golden}")
  message("output:\n${actual}")
  message(FATAL_ERROR "${name}: no golden file ${golden}; create it with "
                      "CATLAS_UPDATE_GOLDEN=1")
endif()
file(READ "${golden}" expected)
if(NOT actual STREQUAL expected)
  file(MAKE_DIRECTORY "${WORK_DIR}")
  set(actual_file "${WORK_DIR}/${name}.actual")
  file(WRITE "${actual_file}" "${actual}")
  find_program(DIFF diff)
  set(diff_text "")
  if(DIFF)
    execute_process(COMMAND "${DIFF}" -u "${golden}" "${actual_file}"
                    OUTPUT_VARIABLE diff_text)
  else()
    set(diff_text "expected:\n${expected}\nactual:\n${actual}")
  endif()
  message("${diff_text}")
  message(FATAL_ERROR "${name}: output of `${command_text}` differs from "
                      "${golden} (diff above; actual in ${actual_file}; "
                      "regenerate with CATLAS_UPDATE_GOLDEN=1 if intended)")
endif()
