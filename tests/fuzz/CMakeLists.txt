# libFuzzer targets (a clang build with -DCATLAS_FUZZ=ON; scripts/fuzz.sh
# runs them). Only the library
# sources the readers need are compiled, instrumented with ASan + UBSan.
# docs/fuzzing.md describes the targets.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CATLAS_FUZZ needs clang (CXX=clang++)")
endif()

set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined
               -fno-omit-frame-pointer -gline-tables-only)
set(fuzz_sources
  world/environment.cpp spec/formula.cpp io/io.cpp io/json_reader.cpp
  io/limits.cpp io/settings.cpp world/lomap.cpp check/monitor.cpp check/replay.cpp
  plan/plan.cpp world/stocks.cpp world/scenario.cpp)
list(TRANSFORM fuzz_sources PREPEND ${PROJECT_SOURCE_DIR}/src/)
add_library(catlas_fuzz_core STATIC ${fuzz_sources})
target_include_directories(catlas_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/src)
target_compile_features(catlas_fuzz_core PUBLIC cxx_std_17)
target_compile_options(catlas_fuzz_core PUBLIC ${fuzz_flags}
  PRIVATE -fsanitize=fuzzer-no-link ${catlas_warnings})
target_compile_definitions(catlas_fuzz_core PUBLIC _GLIBCXX_ASSERTIONS
  PRIVATE CATLAS_VERSION="${PROJECT_VERSION}")
target_link_options(catlas_fuzz_core PUBLIC -fsanitize=address,undefined)
target_link_libraries(catlas_fuzz_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

foreach(target formula scenario lomap plan stocks)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer
    ${catlas_warnings})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE
    CATLAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_${target} PRIVATE catlas_fuzz_core)
  set_target_properties(fuzz_${target} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
