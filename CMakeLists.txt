cmake_minimum_required(VERSION 3.20)
project(pendular VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PENDULAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENDULAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PENDULAR_BUILD_BENCH "Build the Google Benchmark binaries" ON)

# Warnings and sanitizers apply to our targets only, through this interface target.
add_library(pendular_options INTERFACE)
target_compile_options(pendular_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(PENDULAR_SANITIZE)
  target_compile_options(pendular_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(pendular_options INTERFACE -fsanitize=address,undefined)
  # A Python interpreter loading an instrumented module needs the ASan runtime first (and
  # keeps memory to its exit by design: no leak check there).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(PENDULAR_PYTHON_SANITIZER_ENV "LD_PRELOAD=${_libasan};ASAN_OPTIONS=detect_leaks=0")
  set(PENDULAR_SANITIZER_ENV "PENDULAR_SANITIZED=1")
else()
  set(PENDULAR_PYTHON_SANITIZER_ENV "")
  set(PENDULAR_SANITIZER_ENV "")
endif()

find_package(SUNDIALS 6 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
# The Python module links the static libraries into a shared object: position-independent code
# everywhere. Executables are position-independent already (Debian's default, PIE); with no
# semantic interposition -fPIC code inlines and calls as -fPIE code does.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
target_compile_options(pendular_options INTERFACE -fno-semantic-interposition)
# Debian's python3 (the one with numpy and pybind11), whatever python3 comes first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG)
# xxHash (Debian libxxhash-dev): the content digests of table files and the checksums of state
# files and checkpoints.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(nlohmann_json 3 REQUIRED CONFIG)

# Version and commit are baked into the tools and into every table they write.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE PENDULAR_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PENDULAR_GIT_COMMIT)
  set(PENDULAR_GIT_COMMIT "unknown")
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/pendular/version.hpp @ONLY)
add_library(pendular_version INTERFACE)
target_include_directories(pendular_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

# Modules can be switched off to build one alone while developing it.
option(PENDULAR_WITH_BRIDGEGEN "Build bridgegen/" ON)
option(PENDULAR_WITH_DEM "Build dem/" ON)
add_subdirectory(common)
add_subdirectory(csv)
# lammps/ needs LAMMPS (Debian's, or a user's build tree or install: PENDULAR_LAMMPS_ROOT), MPI
# and LAMMPS's full header set (cmake/lammps.cmake); it is on when all three are found.
include(cmake/lammps.cmake)
find_package(MPI QUIET COMPONENTS CXX)
if(LAMMPS_FOUND AND MPI_CXX_FOUND AND EXISTS "${PENDULAR_LAMMPS_SOURCE}/neigh_request.h")
  option(PENDULAR_WITH_LAMMPS "Build lammps/ (pair style pendular)" ON)
else()
  option(PENDULAR_WITH_LAMMPS "Build lammps/ (pair style pendular)" OFF)
endif()
add_subdirectory(tables)
if(PENDULAR_WITH_BRIDGEGEN)
  add_subdirectory(bridgegen)
endif()
if(PENDULAR_WITH_DEM)
  add_subdirectory(dem)
endif()
# The Python module needs bridgegen, dem and Debian's python3 with pybind11 and numpy.
option(PENDULAR_WITH_PYTHON "Build the Python module python/ (pybind11)" ON)
if(PENDULAR_WITH_PYTHON AND PENDULAR_WITH_BRIDGEGEN AND PENDULAR_WITH_DEM AND pybind11_FOUND)
  add_subdirectory(python)
endif()
if(PENDULAR_WITH_LAMMPS)
  add_subdirectory(lammps)
endif()

if(PENDULAR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PENDULAR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
