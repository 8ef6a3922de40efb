# arches: shaken hard-sphere packings, their arches, and a pipeline that stores both.
cmake_minimum_required(VERSION 3.22)
project(arches VERSION 0.1.0 DESCRIPTION "Arches in shaken hard-sphere deposits" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ARCHES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ARCHES_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ARCHES_WERROR "Treat warnings as errors" OFF)
option(ARCHES_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

# Every dependency is a Debian package (scripts/install-deps.sh lists them).
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(Protobuf REQUIRED)          # Debian ships no protobuf CMake config: FindProtobuf
find_package(cppzmq CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(Threads REQUIRED)
# The Python module (pymodule/) is optional: without pybind11 everything else still builds.
set(ARCHES_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib and numpy (Debian packages)")
set(PYTHON_EXECUTABLE ${ARCHES_PYTHON})
find_package(pybind11 CONFIG QUIET)

# Warnings for our own targets only.
add_library(arches_warnings INTERFACE)
target_compile_options(arches_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion $<$<BOOL:${ARCHES_WERROR}>:-Werror>)

set(ARCHES_VERSION_STRING "${PROJECT_VERSION}")

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(transport)
add_subdirectory(analyzer)
add_subdirectory(generator)
add_subdirectory(store)
add_subdirectory(importer)
add_subdirectory(pymodule)

# The executables are what the Docker image and `cmake --install` ship.
include(GNUInstallDirs)
install(TARGETS arches-generator arches-analyzer arches-store arches-import RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/arches/python)

if(ARCHES_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(ARCHES_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

if(ARCHES_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
