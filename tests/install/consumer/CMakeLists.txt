# An out-of-tree project using an installed vlib through its CMake package.
cmake_minimum_required(VERSION 3.16)
project(vlib_consumer LANGUAGES C)
find_package(vlib 0.1 REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE vlib::vlib)             # the shared library
add_executable(consumer_static consumer.c)
target_link_libraries(consumer_static PRIVATE vlib::vlib_static)
