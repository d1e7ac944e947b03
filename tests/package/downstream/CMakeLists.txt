# A project outside rockdem that uses its installed package, as a user's would.
cmake_minimum_required(VERSION 3.18)
project(rockdem_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(rockdem 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE rockdem::rockdem)
