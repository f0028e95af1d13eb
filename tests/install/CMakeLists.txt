# A small project that uses an installed seqsync through find_package (run by the install test).
cmake_minimum_required(VERSION 3.25)
project(seqsync_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(seqsync REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE seqsync::execute seqsync::teach)
