# A project outside saferl that uses only the installed package.
cmake_minimum_required(VERSION 3.25)
project(saferl_consumer LANGUAGES CXX)
find_package(saferl CONFIG REQUIRED)
add_executable(saferl_consumer main.cpp)
target_link_libraries(saferl_consumer PRIVATE saferl::saferl)
