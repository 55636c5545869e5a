cmake_minimum_required(VERSION 3.22)
project(grainflow VERSION 0.1.0 LANGUAGES CXX)

# An optimised build unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRAINFLOW_NATIVE "Tune for the build machine (-march=native)" ON)
option(GRAINFLOW_WERROR "Treat warnings as errors" OFF)
option(GRAINFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRAINFLOW_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
set(GRAINFLOW_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")

find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

add_library(grainflow_warnings INTERFACE)
target_compile_options(grainflow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(GRAINFLOW_WERROR)
  target_compile_options(grainflow_warnings INTERFACE -Werror)
endif()
if(GRAINFLOW_NATIVE)
  add_compile_options(-march=native)
endif()
# sqrt need not set errno (nothing reads it): it then compiles to one instruction, no call
# path, in the pair loop (2% at N = 10^4)
add_compile_options(-fno-math-errno)
if(GRAINFLOW_SANITIZE)
  add_compile_options(-fsanitize=${GRAINFLOW_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${GRAINFLOW_SANITIZE})
endif()

# Provenance: the commit is baked into the binary at configure time.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GRAINFLOW_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRAINFLOW_GIT_COMMIT)
  set(GRAINFLOW_GIT_COMMIT "unknown")
endif()
configure_file(include/grainflow/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/grainflow/core/version.hpp @ONLY)

file(GLOB_RECURSE GRAINFLOW_LIB_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/state/*.cpp src/geometry/*.cpp
     src/neighbor/*.cpp src/contact/*.cpp src/integrate/*.cpp src/measure/*.cpp src/sim/*.cpp src/sweep/*.cpp src/fit/*.cpp)
add_library(grainflow_engine STATIC ${GRAINFLOW_LIB_SOURCES})
target_include_directories(grainflow_engine PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(grainflow_engine PUBLIC OpenMP::OpenMP_CXX Threads::Threads Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE grainflow_warnings)

# GCC 12 reports maybe-uninitialized inside its own AVX-512 intrinsics when Eigen's solvers are
# inlined (a known false positive); it is silenced for the one file that uses Eigen.
set_source_files_properties(src/fit/least_squares.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")

file(GLOB GRAINFLOW_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(grainflow ${GRAINFLOW_APP_SOURCES})
target_link_libraries(grainflow PRIVATE grainflow_engine CLI11::CLI11 grainflow_warnings)
target_compile_definitions(grainflow PRIVATE GRAINFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(GRAINFLOW_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(GRAINFLOW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The homogeneity diagnostic (docs/model.md "Homogeneity"): layer profiles of a sheared flow.
add_executable(grainflow_homogeneity_probe tools/probe/homogeneity_probe.cpp)
target_link_libraries(grainflow_homogeneity_probe PRIVATE grainflow_engine grainflow_warnings)
