find_package(benchmark REQUIRED)
add_executable(saferl_bench bench_core.cpp)
target_link_libraries(saferl_bench PRIVATE saferl benchmark::benchmark benchmark::benchmark_main
  saferl_warnings)
