// Heap allocations are counted by wrapping the C allocator at link time (-Wl,--wrap=malloc ...:
// every call to malloc from the library's and this test's objects lands in __wrap_malloc) and by
// replacing the global operator new. Eigen allocates through malloc, the standard library
// through operator new, so together they see every heap allocation on the measured path.

#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <saferl/nn/gaussian_policy.hpp>
#include <saferl/nn/mlp.hpp>

namespace {
thread_local bool counting = false;
thread_local long allocations = 0;
volatile double sink = 0.0;  // keeps measured allocations from being optimised away
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void __real_free(void* p);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t size);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);

void* __wrap_malloc(std::size_t size) {
  if (counting) ++allocations;
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  if (counting) ++allocations;
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  if (counting) ++allocations;
  return __real_realloc(p, size);
}
void __wrap_free(void* p) { __real_free(p); }
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  if (counting) ++allocations;
  return __real_posix_memalign(p, alignment, size);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  if (counting) ++allocations;
  return __real_aligned_alloc(alignment, size);
}
}

void* operator new(std::size_t size) {
  if (counting) ++allocations;
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { __real_free(p); }
void operator delete(void* p, std::size_t) noexcept { __real_free(p); }

namespace saferl {
namespace {

long allocations_during(const std::function<void()>& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations;
}

// Tests that the counter works: it sees an Eigen allocation and an operator new.
TEST(NoAllocation, CounterSeesAllocations) {
  EXPECT_GE(allocations_during([] {
              Eigen::VectorXd v = Eigen::VectorXd::Random(1000);
              sink = v.sum();
            }), 1);
  EXPECT_GE(allocations_during([] {
              auto* p = new std::vector<double>(100, 1.0);
              sink = (*p)[3];
              delete p;
            }), 1);
}

// Tests that the forward pass over a preallocated batch allocates nothing on the heap, for the
// batch sizes a sampler and an update use, and for a wider network.
TEST(NoAllocation, ForwardPassOverPreparedBatch) {
  std::mt19937_64 rng(1);
  for (const std::vector<int>& sizes :
       {std::vector<int>{9, 64, 32, 2}, std::vector<int>{102, 256, 256, 10}}) {
    Mlp net(MlpSpec{sizes, Activation::tanh, Activation::identity});
    net.initialize_glorot(rng);
    for (Eigen::Index n : {1, 64, 4096, 50000}) {
      const Eigen::MatrixXd x = Eigen::MatrixXd::Random(sizes.front(), n);
      MlpWorkspace ws;
      net.prepare(ws, n);
      EXPECT_EQ(allocations_during([&] { net.forward(x, ws); }), 0)
          << "network " << sizes[1] << " wide, batch " << n;
      // and again, as a sampler does every step
      EXPECT_EQ(allocations_during([&] { net.forward(x, ws); net.forward(x, ws); }), 0);
    }
  }
}

// Tests that the policy's mean over a prepared batch allocates nothing either.
TEST(NoAllocation, PolicyMean) {
  GaussianPolicy policy(GaussianPolicySpec{9, 2, {64, 32}, Activation::tanh, 1.0});
  std::mt19937_64 rng(2);
  policy.initialize(rng);
  const Eigen::MatrixXd obs = Eigen::MatrixXd::Random(9, 64);
  PolicyWorkspace ws;
  policy.mean(obs, ws);
  EXPECT_EQ(allocations_during([&] { policy.mean(obs, ws); }), 0);
}

}  // namespace
}  // namespace saferl
