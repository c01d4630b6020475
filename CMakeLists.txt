cmake_minimum_required(VERSION 3.16)
project(catlas VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CATLAS_WERROR "Treat warnings as errors" OFF)
option(CATLAS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CATLAS_BUILD_TESTS "Build the test suite" ON)
# The Python module (python/, docs/python.md): AUTO builds it when
# pybind11-dev and python3-dev are installed, ON requires them, OFF skips it.
set(CATLAS_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE CATLAS_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(CATLAS_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang)" OFF)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(nlohmann_json 3.2 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)

set(catlas_warnings -Wall -Wextra -Wpedantic -Wshadow)
if(CATLAS_WERROR)
  list(APPEND catlas_warnings -Werror)
endif()

# The fuzz build (build-fuzz/, scripts/fuzz.sh) has the fuzz targets only.
if(CATLAS_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
find_package(CLI11 2 REQUIRED CONFIG)
if(CATLAS_SANITIZE)
  # Everything (library, CLI, tests) is instrumented; libstdc++ assertions
  # catch out-of-range operator[] on std containers as well. GCC 12 gives
  # false -Wmaybe-uninitialized warnings on instrumented code (e.g. in
  # <regex> via Catch2's main); the Release build still checks it.
  list(APPEND catlas_warnings -Wno-maybe-uninitialized)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library: every .cpp under src/<stage>/, subfolders included (as
# src/planner/encoder/ and src/planner/explore/; docs/architecture.md).
# Headers in src/ are private: the library and its tests include them,
# nothing installs them.
file(GLOB_RECURSE catlas_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# The viewer's style sheet and script (src/report/viewer.css, viewer.js) are
# embedded in the library as string constants; editing them re-runs CMake.
set(catlas_viewer_assets
  ${PROJECT_SOURCE_DIR}/src/report/viewer.css
  ${PROJECT_SOURCE_DIR}/src/report/viewer.js)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${catlas_viewer_assets} ${PROJECT_SOURCE_DIR}/src/report/viewer_assets.cpp.in)
file(READ ${PROJECT_SOURCE_DIR}/src/report/viewer.css catlas_viewer_css)
file(READ ${PROJECT_SOURCE_DIR}/src/report/viewer.js catlas_viewer_js)
foreach(asset catlas_viewer_css catlas_viewer_js)
  if(${asset} MATCHES "\\)catlas_(css|js)\"")
    message(FATAL_ERROR "catlas: ${asset} holds the raw string's delimiter")
  endif()
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/src/report/viewer_assets.cpp.in
  ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp @ONLY)
list(APPEND catlas_sources ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
add_library(catlas ${catlas_sources})
add_library(catlas::catlas ALIAS catlas)
target_include_directories(catlas PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(catlas PUBLIC cxx_std_17)
target_compile_options(catlas PRIVATE ${catlas_warnings})
# The version result files state (catlas::version()).
target_compile_definitions(catlas PRIVATE CATLAS_VERSION="${PROJECT_VERSION}")
target_link_libraries(catlas
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::CBC yaml-cpp)
set_target_properties(catlas PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The command-line tool: apps/catlas.cpp (main) and one apps/commands_*.cpp
# per subcommand.
file(GLOB catlas_cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(catlas_cli ${catlas_cli_sources})
set_target_properties(catlas_cli PROPERTIES OUTPUT_NAME catlas)
target_compile_options(catlas_cli PRIVATE ${catlas_warnings})
target_compile_definitions(catlas_cli PRIVATE
  CATLAS_VERSION="${PROJECT_VERSION}")
target_link_libraries(catlas_cli PRIVATE catlas::catlas CLI11::CLI11)

# Installation and the CMake package (find_package(catlas) -> catlas::catlas).
install(TARGETS catlas EXPORT catlasTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS catlas_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/catlas DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The documentation and the examples that `catlas --help` names.
install(FILES README.md LICENSE CITATION.cff
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT catlasTargets NAMESPACE catlas:: FILE catlasTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/catlas)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/catlasConfig.cmake.in
  ${PROJECT_BINARY_DIR}/catlasConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/catlas)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/catlasConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/catlasConfig.cmake
  ${PROJECT_BINARY_DIR}/catlasConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/catlas)

if(NOT CATLAS_PYTHON STREQUAL "OFF")
  add_subdirectory(python)
endif()

if(CATLAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
