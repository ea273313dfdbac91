cmake_minimum_required(VERSION 3.25)
project(coexplore VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COEXPLORE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(COEXPLORE_BUILD_BENCH "Build coexplore_bench (Google Benchmark)" ON)
option(COEXPLORE_ROS "Build the ROS 1 nodes (src/coexplore/ros; Debian's ROS 1 packages)" OFF)
# A second build for the test suite (scripts/test.sh: build-asan).
option(COEXPLORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Only the readers' libFuzzer targets, with clang (scripts/fuzz.sh: build-fuzz).
option(COEXPLORE_FUZZ "Build only the fuzz targets of fuzz/ (needs clang)" OFF)

# GCC notes that passing 32-byte vectors by value changed ABI in GCC 4.6; the
# lane kernels (base/simd.h) are internal inline functions, so no ABI crosses.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-psabi)
endif()
include(cmake/Dependencies.cmake)
if(COEXPLORE_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
if(COEXPLORE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
include(cmake/Layer.cmake)

# The Python module (src/coexplore/python), for Debian's /usr/bin/python3.
# COEXPLORE_PYTHON=AUTO (the default) builds it when pybind11-dev and
# python3-dev are installed, decided afresh at every configure: installing
# them and re-running cmake turns it on. ON requires them, OFF leaves it out
# (a build directory keeps the value it was given). The module links the
# static layers, so they are built position-independent (same results;
# DECISIONS.md, Python bindings).
set(COEXPLORE_PYTHON AUTO CACHE STRING "Build the coexplore Python module (pybind11): AUTO, ON or OFF")
set_property(CACHE COEXPLORE_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
string(TOUPPER "${COEXPLORE_PYTHON}" coexplore_python_mode)
set(COEXPLORE_BUILD_PYTHON OFF)
if(coexplore_python_mode STREQUAL "AUTO" OR COEXPLORE_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(COEXPLORE_BUILD_PYTHON ON)
  elseif(coexplore_python_mode STREQUAL "AUTO")
    message(STATUS "coexplore: the Python module is left out: no pybind11 or Python development files "
                   "(Debian: pybind11-dev python3-dev; then re-run cmake)")
  else()
    message(FATAL_ERROR "COEXPLORE_PYTHON=${COEXPLORE_PYTHON} needs Python 3 development files and pybind11 "
                        "(Debian: python3-dev pybind11-dev), or COEXPLORE_PYTHON=AUTO or OFF")
  endif()
endif()
if(COEXPLORE_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # -fPIC alone lets another shared object interpose the layers' functions, so
  # GCC stops inlining them into each other (a trial ran 3.5% more
  # instructions); nothing interposes them.
  add_compile_options(-fno-semantic-interposition)
endif()

if(COEXPLORE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Layers, in dependency order: each may use only the ones before it.
add_subdirectory(src/coexplore/base)
add_subdirectory(src/coexplore/sensor)
add_subdirectory(src/coexplore/map)
add_subdirectory(src/coexplore/io)
add_subdirectory(src/coexplore/objective)
add_subdirectory(src/coexplore/planning)
add_subdirectory(src/coexplore/engine)
add_subdirectory(src/coexplore/sim)
add_subdirectory(src/coexplore/experiments)
add_subdirectory(src/coexplore/cli)
if(COEXPLORE_ROS)
  add_subdirectory(src/coexplore/ros)
endif()
add_subdirectory(fuzz)
if(COEXPLORE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/Install.cmake)
if(COEXPLORE_BUILD_PYTHON)
  add_subdirectory(src/coexplore/python)
endif()

# The figure scripts' own tests (Debian's python3-matplotlib, /usr/bin/python3).
if(COEXPLORE_BUILD_TESTS)
  add_test(NAME python_hardware_comparison
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_hardware_comparison.py)
  add_test(NAME python_sweep_summary COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_sweep_summary.py)
  add_test(NAME python_moving_human_report
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_moving_human_report.py)
  add_test(NAME python_ablation_summary
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_ablation_summary.py)
  add_test(NAME python_study_figures COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/python/test_study_figures.py)
  set_tests_properties(python_hardware_comparison python_sweep_summary python_moving_human_report
                       python_ablation_summary python_study_figures PROPERTIES LABELS python)
  # The installed package from outside: install into a scratch prefix, then
  # configure, build and run examples/consumer against it alone.
  add_test(NAME install_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/install_consumer
                   -DCXX=${CMAKE_CXX_COMPILER} "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                   -P ${PROJECT_SOURCE_DIR}/examples/consumer/check_install.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 900)
endif()
