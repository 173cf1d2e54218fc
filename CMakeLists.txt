cmake_minimum_required(VERSION 3.25)
project(prehend VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PREHEND_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(PREHEND_BUILD_TESTS "Build the test suite" ON)
option(PREHEND_BUILD_BENCH "Build the benchmarks" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})  # build/libprehend_<module>.a, as before

if(PREHEND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own code; third-party headers come in as SYSTEM includes.
set(PREHEND_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wno-unused-parameter)

# Each module finds its own third-party packages in src/<module>/CMakeLists.txt; their imported
# targets are global, so the tests, the benchmarks and the modules above can link them too.
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)
include(cmake/PrehendModule.cmake)

# One static library per module, in dependency order: each module uses only modules above it
# in this list (docs/architecture.md, generated from these targets by scripts/module-graph).
set(PREHEND_MODULE_ORDER
  resources geometry io body physics features data learn comfort robot simulation recognize
  twohand synth batch serve grasp_file)
foreach(_module IN LISTS PREHEND_MODULE_ORDER)
  add_subdirectory(src/${_module})
endforeach()
add_subdirectory(src/cli)  # the `prehend` executable, above every module

# The C++ package: cmake --install build --prefix P (docs/cpp-api.md).
include(cmake/PrehendInstall.cmake)

if(PREHEND_BUILD_TESTS OR (PREHEND_BUILD_BENCH AND NOT PREHEND_SANITIZE))
  include(cmake/PrehendPclReference.cmake)  # PCL 1.13 for tests/pcl and bench/ only
endif()
if(PREHEND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PREHEND_BUILD_BENCH AND NOT PREHEND_SANITIZE)
  add_subdirectory(bench)
endif()

# The module graph as built (scripts/module-graph renders it into docs/architecture.md).
include(cmake/PrehendModuleGraph.cmake)

# ---- python (issue 20, docs/python.md): the `prehend` Python module for Debian's python3, last:
# it links what the `prehend` executable links. Not under the sanitizers (it loads into python3).
option(PREHEND_PYTHON "Build the Python module (pybind11)" ON)
set(PREHEND_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the python3 the module is built for")
if(PREHEND_PYTHON AND NOT PREHEND_SANITIZE)
  add_subdirectory(python)
endif()
