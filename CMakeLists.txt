cmake_minimum_required(VERSION 3.25)
project(soro VERSION 0.1.0 LANGUAGES C CXX)

# soro: soft-robot simulation and control with real-time FEM, hosted in Simbody.
# Units everywhere: mm, kg, s (forces in mN, stresses in kPa).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The Simbody NDEBUG trap (design.md): Debian's libSimTK is built without NDEBUG and its headers
# change class layout under NDEBUG, so any translation unit that includes Simbody headers with
# -DNDEBUG segfaults in realizeTopology. We therefore strip NDEBUG from the global optimised
# flags and add it back only on the pure numerics sources (Eigen/CHOLMOD, no Simbody include);
# see soro_numerics_sources() in plugin/CMakeLists.txt. plugin/core/Simbody.h refuses NDEBUG.
foreach(flags CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_MINSIZEREL)
  string(REGEX REPLACE "(^| )-DNDEBUG( |$)" " " ${flags} "${${flags}}")
endforeach()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

# The checking build (docs/robustness.md): SORO_SANITIZE instruments every target with those
# sanitizers (e.g. address,undefined); SORO_BUILD_FUZZERS (clang only) also instruments it for
# libFuzzer's coverage and builds the fuzz targets of tests/fuzz.
set(SORO_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
option(SORO_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(SORO_SANITIZE)
  add_compile_options(-fsanitize=${SORO_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SORO_SANITIZE})
endif()
if(SORO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SORO_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link
    -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/tests/fuzz/coverage_ignorelist.txt)
endif()

option(SORO_BUILD_TESTS "Build the test suite" ON)
option(SORO_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SORO_BUILD_EXAMPLES "Build the example plugins" ON)

find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(pugixml REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
find_package(Qhull REQUIRED CONFIG)
find_package(Threads REQUIRED)

# SuiteSparse 5 on Debian 12 ships no CMake config: locate CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(soro_cholmod INTERFACE)
target_include_directories(soro_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(soro_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

add_subdirectory(plugin)

if(SORO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(SORO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(SORO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
