# A project outside the labanseg tree: finds the installed package and uses both targets.
cmake_minimum_required(VERSION 3.20)
project(labanseg_consumer LANGUAGES C CXX)
find_package(labanseg 0.1 REQUIRED COMPONENTS runtime plugin)
add_executable(consumer_c consumer_c.c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(consumer_c PRIVATE labanseg::plugin m)
add_executable(consumer_cpp consumer_cpp.cpp)
target_link_libraries(consumer_cpp PRIVATE labanseg::runtime)
