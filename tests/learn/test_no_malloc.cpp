// "No allocation inside the time loop": this binary links the learn layer as every other target
// does (dkf_learn, compiled once) and counts the heap allocations of the process inside the checked
// windows: every operator new (std::vector, std::string), replaced below, and every call of the C
// allocation functions (malloc, calloc, realloc, aligned_alloc, posix_memalign) from the statically
// linked code -- the learn library, where all of Eigen's allocations are inlined (Eigen allocates
// with std::malloc / std::realloc), and this file. The linker redirects those calls to the counting
// __wrap_ functions below (GNU ld's and lld's --wrap, tests/learn/CMakeLists.txt); under the
// sanitizers __real_malloc is AddressSanitizer's malloc, so its checks stay. Shapes are small:
// Eigen's matrix-product packing buffers live on the stack up to EIGEN_STACK_ALLOCATION_LIMIT
// (128 KiB) and on the heap beyond, which is Eigen's choice, not ours.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "learn/conv_net.hpp"
#include "learn/data_parallel.hpp"
#include "learn/gemm.hpp"
#include "learn/optimizer.hpp"
#include "learn/sequence_model.hpp"

namespace {
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
// Allocations of both kinds so far.
long allocations() {
  return g_news + g_mallocs;
}
}  // namespace

// Counting replacements of the global allocation functions ([new.delete.single]); the array
// forms forward to these (the aligned ones do not; nothing here uses them). Not inlined: GCC
// would otherwise pair a call of new with free() and warn (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

// The C allocation functions as the linker's --wrap=<name> sees them: a call of malloc in the
// statically linked objects reaches __wrap_malloc, __real_malloc is the C library's (or the
// sanitizer runtime's) malloc. (The operator new above calls malloc too, so it counts twice: only
// differences over a window where both must stay zero are compared.)
extern "C" {
void* __real_malloc(std::size_t n);
void* __real_calloc(std::size_t count, std::size_t n);
void* __real_realloc(void* p, std::size_t n);
void* __real_aligned_alloc(std::size_t alignment, std::size_t n);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t n);
void* __wrap_malloc(std::size_t n) {
  ++g_mallocs;
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t count, std::size_t n) {
  ++g_mallocs;
  return __real_calloc(count, n);
}
void* __wrap_realloc(void* p, std::size_t n) {
  ++g_mallocs;
  return __real_realloc(p, n);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t n) {
  ++g_mallocs;
  return __real_aligned_alloc(alignment, n);
}
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  ++g_mallocs;
  return __real_posix_memalign(p, alignment, n);
}
}

using namespace dkf::learn;

// The instrument itself: a container's allocation is counted (otherwise the tests below pass
// whatever the library does).
TEST(NoMallocCounter, SeesOperatorNew) {
  const long before = g_news;
  auto* v = new std::vector<int>(100);
  EXPECT_GE(g_news - before, 2);
  delete v;
}

// And Eigen's allocations, which go to malloc: one made here, and those the library's own code
// makes (the model's parameters and workspaces are sized in src/learn/sequence_model.cpp).
TEST(NoMallocCounter, SeesEigensMalloc) {
  long before = g_mallocs;
  {
    Mat<float> a(100, 100);
    a.setZero();
    EXPECT_EQ(a.sum(), 0.0f);
  }
  EXPECT_GE(g_mallocs - before, 1);
  ModelSpec s;
  s.input_size = 3;
  s.hidden_sizes = {8};
  s.output_size = 2;
  before = g_mallocs;
  SequenceModel<float> m(s, 1);
  EXPECT_GE(g_mallocs - before, 1);
}

class NoMalloc : public ::testing::TestWithParam<CellType> {
 protected:
  ModelSpec spec() const {
    ModelSpec s;
    s.cell = GetParam();
    s.input_size = 3;
    s.hidden_sizes = {8, 6};
    s.output_size = 2;
    s.loss = LossType::GaussianNll;
    return s;
  }
};

TEST_P(NoMalloc, StepAndTrainingPassAllocateNothingOnceWarm) {
  SequenceModel<float> m(spec(), 1);
  m.input_normalizer.set_identity(3);
  m.output_normalizer.set_identity(2);
  const int T = 5, B = 4;
  const Mat<float> X = Mat<float>::Random(3, T * B), Y = Mat<float>::Random(2, T * B);
  const Vec<float> x = Vec<float>::Random(3);
  OptimizerOptions o;
  o.type = OptimizerType::Adam;
  Optimizer<float> opt(o, m.parameter_count());
  // Warm-up: the first call of each shape sizes the workspace.
  m.step(x);
  m.forward(X, T, B);
  m.backward(Y);
  opt.step(m.parameters(), m.gradients());
  const long before = allocations();
  for (int k = 0; k < 10; ++k) m.step(x);
  // A whole training step: gradients zeroed, forward, backward through time, the update.
  float L = 0;
  for (int k = 0; k < 3; ++k) {
    m.zero_grad();
    m.forward(X, T, B);
    L = m.backward(Y);
    opt.step(m.parameters(), m.gradients());
  }
  EXPECT_EQ(allocations() - before, 0) << "heap allocation inside the step or the training step";
  EXPECT_TRUE(std::isfinite(L));
}

// The training step as the Trainer runs it with two threads: the batch split over replicas.
TEST_P(NoMalloc, DataParallelTrainingStepAllocatesNothingOnceWarm) {
  SequenceModel<float> m(spec(), 1);
  DataParallel<float> par(m, 2);
  const int T = 5, B = 6;
  const Mat<float> X = Mat<float>::Random(3, T * B), Y = Mat<float>::Random(2, T * B);
  OptimizerOptions o;
  Optimizer<float> opt(o, m.parameter_count());
  for (int k = 0; k < 2; ++k) {  // warm-up, the OpenMP thread pool included
    m.zero_grad();
    par.forward(X, T, B, k > 0);
    par.backward(Y);
    opt.step(m.parameters(), m.gradients());
  }
  const long before = allocations();
  float L = 0;
  for (int k = 0; k < 3; ++k) {
    m.zero_grad();
    par.forward(X, T, B, true);
    L = par.backward(Y);
    opt.step(m.parameters(), m.gradients());
  }
  EXPECT_EQ(allocations() - before, 0) << "heap allocation inside the data-parallel training step";
  EXPECT_TRUE(std::isfinite(L));
}

// At the benchmark's size the products' packing buffers exceed Eigen's stack limit, so Eigen's
// products would allocate; the layer's own float product (learn/gemm.hpp) keeps its buffers. Only
// where that product runs (AVX-512): elsewhere Eigen's allocation is expected.
TEST_P(NoMalloc, LargeFloatTrainingStepAllocatesNothingOnceWarm) {
  {
    Mat<float> a = Mat<float>::Random(64, 64), c = Mat<float>::Zero(64, 64);
    if (!fast_gemm(64, 64, 64, a.data(), 1, 64, a.data(), 1, 64, c.data(), 1, 64, true))
      GTEST_SKIP() << "the layer's float product does not run on this machine";
  }
  ModelSpec s;
  s.cell = GetParam();
  s.input_size = 15;
  s.hidden_sizes = {128};
  s.output_size = 15;
  SequenceModel<float> m(s, 1);
  const int T = 6, B = 64;
  const Mat<float> X = Mat<float>::Random(15, T * B), Y = Mat<float>::Random(15, T * B);
  OptimizerOptions o;
  Optimizer<float> opt(o, m.parameter_count());
  m.zero_grad();
  m.forward(X, T, B);
  m.backward(Y);
  opt.step(m.parameters(), m.gradients());
  const long before = allocations();
  float L = 0;
  for (int k = 0; k < 2; ++k) {
    m.zero_grad();
    m.forward(X, T, B);
    L = m.backward(Y);
    opt.step(m.parameters(), m.gradients());
  }
  EXPECT_EQ(allocations() - before, 0) << "heap allocation inside a large training step";
  EXPECT_TRUE(std::isfinite(L));
}

INSTANTIATE_TEST_SUITE_P(AllLayers, NoMalloc,
                         ::testing::Values(CellType::Rnn, CellType::Lstm, CellType::Gru));

TEST(NoMallocConv, PushAndWarmTrainingPassAllocateNothing) {
  ConvNetSpec s;  // AI-IMU's size, with dropout
  s.dropout = 0.2;
  ConvNet<float> net(s, 1);
  net.input_normalizer.set_identity(6);
  const Mat<float> raw = Mat<float>::Random(6, 40);
  const int W = 20, B = 2;  // small: Eigen's packing buffers stay on the stack
  const Mat<float> X = Mat<float>::Random(6, W * B);
  const Mat<float> dY = Mat<float>::Random(2, B * net.output_length(W));
  net.forward(X, W, B, true);
  net.backward(dY);
  int outputs = 0;
  const long before = allocations();
  for (int n = 0; n < 40; ++n) outputs += net.push(raw.col(n).data()) != nullptr;
  net.reset_stream();
  for (int n = 0; n < 40; ++n) outputs += net.push(raw.col(n).data()) != nullptr;
  net.zero_grad();
  net.forward(X, W, B, true);
  net.backward(dY);
  EXPECT_EQ(allocations() - before, 0)
      << "heap allocation inside the streaming or the training pass";
  EXPECT_EQ(outputs, 2 * (40 - net.receptive_field() + 1));
  EXPECT_TRUE(net.gradients().allFinite());
}
