find_package(benchmark REQUIRED)
add_executable(saferl_bench bench_core.cpp)
target_link_libraries(saferl_bench PRIVATE saferl benchmark::benchmark benchmark::benchmark_main
  saferl_warnings)

add_executable(saferl_bench_envs bench_envs.cpp)
target_link_libraries(saferl_bench_envs PRIVATE saferl mujoco::mujoco saferl_warnings)
