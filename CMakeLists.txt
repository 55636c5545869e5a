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
option(GRAINFLOW_PCH "Precompile the third-party headers (json, CLI11, GoogleTest): the suite and the CLI build in 0.9x the time" ON)
set(GRAINFLOW_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")

find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(ZLIB REQUIRED)  # checkpoints are gzipped (core/gzip.hpp)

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
  # -g1: line tables only, all a sanitizer's stack trace prints (file and line); full -g made
  # each file compile 1.3x to 1.6x slower (much of it variable tracking)
  add_compile_options(-fsanitize=${GRAINFLOW_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${GRAINFLOW_SANITIZE})
endif()

# Provenance: the commit checked out when the binary is built, written into every result
# (cmake/write_version.cmake; refreshed by every build, not only by a configure).
set(GRAINFLOW_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
                           -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${GRAINFLOW_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake)
add_custom_target(grainflow_version
                  COMMAND ${CMAKE_COMMAND} ${GRAINFLOW_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/grainflow/core/version.hpp
                  COMMENT "grainflow: the commit for the results' provenance")

file(GLOB_RECURSE GRAINFLOW_LIB_SOURCES CONFIGURE_DEPENDS src/core/*.cpp src/state/*.cpp src/geometry/*.cpp
     src/neighbor/*.cpp src/contact/*.cpp src/integrate/*.cpp src/measure/*.cpp src/sim/*.cpp src/run/*.cpp src/sweep/*.cpp src/fit/*.cpp)
add_library(grainflow_engine STATIC ${GRAINFLOW_LIB_SOURCES})
# psi's and the MSD's sums are paired a block of samples at a time as vectors; GCC may fuse a
# multiply and add (FMA) in vector lanes and not in a scalar loop (it did on this project's
# machine, by its tuning for the CPU), so the sums would depend on the block and the CPU. Without
# contraction they are the bits of one sample at a time (tests/measure/test_autocorrelation.cpp).
set_source_files_properties(src/measure/autocorrelation.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
add_dependencies(grainflow_engine grainflow_version)
include(GNUInstallDirs)
target_include_directories(grainflow_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(grainflow_engine PUBLIC OpenMP::OpenMP_CXX Threads::Threads Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:grainflow_warnings>)

# Most of a translation unit's compile time here is parsing nlohmann/json, CLI11 and GoogleTest
# (150k preprocessed lines a test file; -fsyntax-only is 60-75% of its compile): each target
# parses them once. Only third-party and standard headers go in, so a grainflow header still
# has to include what it uses (install.consumer compiles the installed headers without them).
if(GRAINFLOW_PCH)
  target_precompile_headers(grainflow_engine PRIVATE <nlohmann/json.hpp> <vector> <string> <algorithm> <cmath>)
endif()

# GCC 12 reports maybe-uninitialized inside its own AVX-512 intrinsics when Eigen's solvers are
# inlined (a known false positive); it is silenced for the two files that use Eigen's solvers.
set_source_files_properties(src/fit/least_squares.cpp src/measure/ring_fit.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")

file(GLOB GRAINFLOW_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(grainflow ${GRAINFLOW_APP_SOURCES})
add_dependencies(grainflow grainflow_version)
target_link_libraries(grainflow PRIVATE grainflow_engine CLI11::CLI11 grainflow_warnings)
# where `reproduce` finds sweeps/, tools/figures.py and results/reference/: the source tree, or
# once installed (and the source tree gone) <prefix>/share/grainflow beside the binary
target_compile_definitions(grainflow PRIVATE GRAINFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(GRAINFLOW_SANITIZE)
  # checked, not timed: the front end's run time is the engine's, and without optimisation its
  # files compile 1.35x to 1.55x faster (measured on one CLI and one test file); the engine keeps -O1
  target_compile_options(grainflow PRIVATE -O0)
endif()
if(GRAINFLOW_PCH)
  target_precompile_headers(grainflow PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <vector> <string>)
endif()

# Installation: the binary, the engine library and its headers, and a CMake package, so that
# another project can find_package(grainflow) and link grainflow::engine; cpack -G DEB makes a
# Debian package of the same (tests/install/install_consumer.sh checks it).
include(CMakePackageConfigHelpers)
set_target_properties(grainflow_engine PROPERTIES EXPORT_NAME engine)
install(TARGETS grainflow grainflow_engine EXPORT grainflowTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/grainflow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/grainflow/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainflow/core)
set(GRAINFLOW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/grainflow)
install(EXPORT grainflowTargets NAMESPACE grainflow:: DESTINATION ${GRAINFLOW_CMAKE_DIR})
configure_package_config_file(cmake/grainflowConfig.cmake.in ${CMAKE_BINARY_DIR}/grainflowConfig.cmake
                              INSTALL_DESTINATION ${GRAINFLOW_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/grainflowConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/grainflowConfig.cmake ${CMAKE_BINARY_DIR}/grainflowConfigVersion.cmake
        DESTINATION ${GRAINFLOW_CMAKE_DIR})
# what `grainflow reproduce` reads besides the binary: the sweeps, the figure script, the references
install(DIRECTORY sweeps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/grainflow/sweeps FILES_MATCHING PATTERN "*.json")
install(PROGRAMS tools/figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/grainflow/tools)
install(DIRECTORY results/reference DESTINATION ${CMAKE_INSTALL_DATADIR}/grainflow/results)

set(CPACK_PACKAGE_NAME grainflow)
set(CPACK_PACKAGE_VENDOR "grainflow")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "DEM engine for 2D plane shear of frictional disks (Lees-Edwards), with its CMake package")
set(CPACK_PACKAGE_CONTACT "grainflow developers")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "grainflow developers")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libgomp1, libstdc++6, zlib1g-dev, libeigen3-dev, nlohmann-json3-dev, python3-matplotlib")
set(CPACK_GENERATOR DEB)
include(CPack)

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
