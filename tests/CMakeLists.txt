# One test file per header, mirroring include/grainflow/<layer>/.
file(GLOB_RECURSE GRAINFLOW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_executable(grainflow_tests ${GRAINFLOW_TEST_SOURCES})
target_link_libraries(grainflow_tests PRIVATE grainflow_engine GTest::gtest_main grainflow_warnings)
target_compile_definitions(grainflow_tests PRIVATE GRAINFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# the plain loops that psi's blocked sums are compared with bit for bit, compiled as the engine's file is
set_source_files_properties(measure/test_autocorrelation.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(GRAINFLOW_SANITIZE)  # the tests' own code unoptimised, as the front end's (CMakeLists.txt says why)
  target_compile_options(grainflow_tests PRIVATE -O0)
endif()
if(GRAINFLOW_PCH)  # (CMakeLists.txt says why)
  target_precompile_headers(grainflow_tests PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <vector> <string> <algorithm> <cmath>)
endif()
include(GoogleTest)
# ctest -j2 runs two 2-thread tests on 2 cores: threads that spin at OpenMP barriers would then
# starve the ones with work (measured: a 23 s test took over 10 minutes), so tests block instead
# (not under ThreadSanitizer: libomp's sleeping barrier is not annotated for it and reports a
# race inside libomp's own mutex; that run is serial anyway)
if(GRAINFLOW_SANITIZE MATCHES "thread")
  gtest_discover_tests(grainflow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
else()
  gtest_discover_tests(grainflow_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endif()

# The command line itself: bad input is refused with exit status 2 and no output file.
add_test(NAME cli.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_bad_input.sh $<TARGET_FILE:grainflow>)
# kill -9 during a sweep, repeatedly, then resume: the database equals the uninterrupted one.
add_test(NAME cli.kill_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/kill_resume.sh $<TARGET_FILE:grainflow>)
# SIGINT: checkpoint, consistent database, exit 130 with how to resume; a re-run completes.
add_test(NAME cli.sigint_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/sigint_resume.sh $<TARGET_FILE:grainflow>)
add_test(NAME cli.clone_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/clone_resume.sh $<TARGET_FILE:grainflow>)
# unwritable or corrupt database, a full disk, a blow-up, an unstable time step: clear errors, nothing lost
add_test(NAME cli.faults COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_faults.sh $<TARGET_FILE:grainflow>)
# two sweeps writing one database at once, one killed with -9 in each round, while a reader loops: every
# record reported completed is there and whole, no reader sees a partial one, nothing is duplicated
add_test(NAME cli.two_writers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/two_writers.sh $<TARGET_FILE:grainflow>)
# a sweep split with --shard k/n and merged equals the unsharded one; bad --shard is refused
add_test(NAME cli.shard_merge COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/shard_merge.sh $<TARGET_FILE:grainflow>)
# every command that reads a database refuses a missing path, a directory, an empty file and a
# non-database with exit 2, naming the path and the reason, leaving no file behind
add_test(NAME cli.read_refusals COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/read_refusals.sh $<TARGET_FILE:grainflow>)
# `run` and a sweep's jobs predict their cost and wall time, then print progress with an ETA
add_test(NAME cli.run_progress COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/run_progress.sh $<TARGET_FILE:grainflow>)
# cmake --install into a temporary prefix, then a tiny project finds it with find_package(grainflow)
add_test(NAME install.consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer.sh ${CMAKE_BINARY_DIR}
                                       ${CMAKE_SOURCE_DIR})
