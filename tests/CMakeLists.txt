find_package(GTest REQUIRED)
include(GoogleTest)

function(saferl_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE saferl GTest::gtest GTest::gtest_main saferl_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

saferl_test(test_cpo_dual test_cpo_dual.cpp)
saferl_test(test_conjugate_gradient test_conjugate_gradient.cpp)
saferl_test(test_line_search test_line_search.cpp)
saferl_test(test_mlp test_mlp.cpp)
saferl_test(test_gaussian_policy test_gaussian_policy.cpp)
saferl_test(test_adam test_adam.cpp)

# counts heap allocations by wrapping the C allocator at link time: possible only when the
# library's objects are linked into the test (static library)
if(NOT BUILD_SHARED_LIBS)
  saferl_test(test_no_allocation test_no_allocation.cpp)
  target_link_options(test_no_allocation PRIVATE
    -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
    -Wl,--wrap=posix_memalign -Wl,--wrap=aligned_alloc)
endif()
