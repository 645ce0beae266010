# A downstream project: only find_package(aerial) and the public header.
cmake_minimum_required(VERSION 3.22)
project(aerial_consumer C)
find_package(aerial 1.0 CONFIG REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE aerial::aerial)
