# A tiny project that uses an installed grainflow: find_package, link the engine, run it.
cmake_minimum_required(VERSION 3.22)
project(grainflow_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(grainflow 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE grainflow::engine)
