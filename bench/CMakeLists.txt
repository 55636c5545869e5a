# Google Benchmark kernels (micro level); the whole time-step loop is `grainflow bench`.
file(GLOB GRAINFLOW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(GRAINFLOW_BENCH_SOURCES)
  add_executable(grainflow_bench ${GRAINFLOW_BENCH_SOURCES})
  target_link_libraries(grainflow_bench PRIVATE grainflow_engine benchmark::benchmark grainflow_warnings)
endif()
