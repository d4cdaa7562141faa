# A user's project: the toolbox found as an installed package.
cmake_minimum_required(VERSION 3.25)
project(fdi_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(fdi 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE fdi::synthesis fdi::model fdi::analysis fdi::runtime)
