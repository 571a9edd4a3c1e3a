# A user's own task with saferl, built against the installed package:
#   cmake -S examples/custom_task -B build-example -DCMAKE_PREFIX_PATH=<saferl's prefix>
#   cmake --build build-example
#   ./build-example/train_dot_reach runs/dot-reach 30          # the library's calls
#   saferl train --plugin ./build-example/libdot_reach_plugin.so --env DotReach --cost-limit 2
cmake_minimum_required(VERSION 3.25)
project(saferl_custom_task LANGUAGES CXX)
find_package(saferl CONFIG REQUIRED)

add_executable(train_dot_reach train.cpp)
target_link_libraries(train_dot_reach PRIVATE saferl::saferl)

# a plugin links no saferl library: the saferl executable that loads it provides one
add_library(dot_reach_plugin MODULE plugin.cpp)
target_link_libraries(dot_reach_plugin PRIVATE saferl::plugin)
