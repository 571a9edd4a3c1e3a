# A project outside saferl that uses only the installed package.
cmake_minimum_required(VERSION 3.25)
project(saferl_consumer LANGUAGES CXX)
find_package(saferl CONFIG REQUIRED)
add_executable(saferl_consumer main.cpp)
target_link_libraries(saferl_consumer PRIVATE saferl::saferl)
# the MPI piece, when the package has it
if(TARGET saferl::mpi)
  target_link_libraries(saferl_consumer PRIVATE saferl::mpi)
  target_compile_definitions(saferl_consumer PRIVATE CONSUMER_HAS_MPI=1)
endif()
