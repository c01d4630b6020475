# The Python module `catlas` (docs/python.md): the package python/catlas/
# (pure Python) and the pybind11 extension catlas._catlas (python/src/), laid
# out in the build tree as <build>/python/catlas/, so that
# PYTHONPATH=<build>/python imports it; `cmake --install` puts the package
# into the interpreter's site-packages for the install prefix.

# On its own (cmake -S python): the module against an installed catlas
# (find_package(catlas), e.g. CMAKE_PREFIX_PATH=<prefix of cmake --install>),
# building only the extension: what setup.py does with CATLAS_PREFIX.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.16)
  project(catlas_python LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  include(GNUInstallDirs)
  find_package(catlas CONFIG REQUIRED)
  set(CATLAS_PYTHON ON)
  set(catlas_python_version ${catlas_VERSION})
  set(catlas_warnings -Wall -Wextra -Wpedantic -Wshadow)
else()
  set(catlas_python_version ${PROJECT_VERSION})
endif()

# The Debian interpreter (python3 from the archive), not whichever python3
# comes first on PATH (pyenv, conda): the module must match the python3-dev
# headers, numpy and pytest the setup script installs. Override with
# -DPython3_EXECUTABLE=... for another interpreter (with its headers).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "The Python interpreter the module is built for")
endif()
if(CATLAS_PYTHON STREQUAL "ON")
  set(catlas_python_required REQUIRED)
else()
  set(catlas_python_required QUIET)
endif()
find_package(Python3 3.7 ${catlas_python_required}
  COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  # pybind11 uses the interpreter found above (its FindPython mode).
  find_package(pybind11 2.6 ${catlas_python_required} CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "catlas: Python module not built (needs python3-dev and "
                 "pybind11-dev; -DCATLAS_PYTHON=ON makes it required)")
  return()
endif()

set(catlas_python_dir ${CMAKE_CURRENT_BINARY_DIR}/catlas)
# NO_EXTRAS: no link-time optimisation (a slow serial link) and no strip.
pybind11_add_module(catlas_python MODULE NO_EXTRAS
  src/module.cpp src/convert.cpp src/bindings_scenario.cpp
  src/bindings_plan.cpp src/bindings_run.cpp src/simulate.cpp
  src/repair.cpp)
set_target_properties(catlas_python PROPERTIES
  OUTPUT_NAME _catlas
  LIBRARY_OUTPUT_DIRECTORY ${catlas_python_dir})
target_compile_options(catlas_python PRIVATE ${catlas_warnings})
target_compile_definitions(catlas_python PRIVATE
  CATLAS_VERSION="${catlas_python_version}")
target_link_libraries(catlas_python PRIVATE catlas::catlas)

# The pure-Python part, its type stubs and the py.typed marker, copied next
# to the extension (again whenever they change: configure_file makes the
# build re-run CMake).
file(GLOB catlas_python_sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/catlas/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/catlas/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/catlas/py.typed)
foreach(source ${catlas_python_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${catlas_python_dir}/${name} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the install prefix:
# the interpreter's own site directory under CMAKE_INSTALL_PREFIX if it has
# one (Debian's python3 with /usr/local: lib/python3.11/dist-packages),
# else lib/pythonX.Y/site-packages.
execute_process(
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/site_dir.py
          ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE catlas_site_dir OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE catlas_site_rc)
if(NOT catlas_site_rc STREQUAL "0" OR catlas_site_dir STREQUAL "")
  message(FATAL_ERROR "catlas: cannot ask ${Python3_EXECUTABLE} for its "
                      "site-packages folder")
endif()
set(CATLAS_PYTHON_INSTALL_DIR "${catlas_site_dir}" CACHE STRING
  "Where cmake --install puts the Python package catlas (relative to the prefix)")
message(STATUS "catlas: Python module for ${Python3_EXECUTABLE} "
               "(${Python3_VERSION}), installed into "
               "<prefix>/${CATLAS_PYTHON_INSTALL_DIR}")
install(TARGETS catlas_python
  LIBRARY DESTINATION ${CATLAS_PYTHON_INSTALL_DIR}/catlas)
install(FILES ${catlas_python_sources}
  DESTINATION ${CATLAS_PYTHON_INSTALL_DIR}/catlas)
