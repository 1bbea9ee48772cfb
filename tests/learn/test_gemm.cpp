// The learn layer's own float product (learn/gemm.hpp) against a float64 reference, and a float
// model whose products take it against the same model in float64 (Eigen's products): only
// rounding may differ. The layer's products run twice: as they fall on this machine, and with the
// portable path forced (Eigen allowed two threads: fast_gemm then declines everywhere), so the
// portable products are checked on every machine. Only the direct calls of the AVX-512 kernel skip
// where it declines.
#include <gtest/gtest.h>

#include <random>
#include <tuple>
#include <vector>

#include "learn/gemm.hpp"
#include "learn/sequence_model.hpp"

using namespace dkf::learn;

namespace {

Mat<float> random_float(Eigen::Index r, Eigen::Index c, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  Mat<float> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

// Largest error relative to the bound sum_k |a_ik| |b_kj| of float rounding in a dot product.
template <class C, class A, class B>
double scaled_error(const C& got, const Mat<double>& ref, const A& a, const B& b) {
  const Mat<double> bound =
      a.template cast<double>().cwiseAbs() * b.template cast<double>().cwiseAbs();
  double worst = 0;
  for (Eigen::Index j = 0; j < ref.cols(); ++j)
    for (Eigen::Index i = 0; i < ref.rows(); ++i)
      worst = std::max(worst, std::abs(double(got(i, j)) - ref(i, j)) / (bound(i, j) + 1.0));
  return worst;
}

/// While alive, fast_gemm declines (it leaves a product to Eigen when Eigen may use more than one
/// thread outside a parallel region), so every product takes the portable path.
class PortablePath {
 public:
  PortablePath() : threads_(Eigen::nbThreads()) { Eigen::setNbThreads(2); }
  ~PortablePath() { Eigen::setNbThreads(threads_); }
  PortablePath(const PortablePath&) = delete;
  PortablePath& operator=(const PortablePath&) = delete;

 private:
  int threads_;
};

/// Whether the kernel takes a product of this size now.
bool kernel_takes(int m, int n, int k) {
  const Mat<float> A = Mat<float>::Zero(m, k), B = Mat<float>::Zero(k, n);
  Mat<float> C = Mat<float>::Zero(m, n);
  return fast_gemm(m, n, k, A.data(), 1, m, B.data(), 1, k, C.data(), 1, m, true);
}

using Shape = std::tuple<int, int, int>;
class FastGemm : public ::testing::TestWithParam<Shape> {};

// Every layout the layer hands over (column-major, row-major maps, transposes, blocks with an
// outer stride), edge tiles in both directions, depths across the KC block, and C = A B as well
// as C += A B.
void check_every_layout(int m, int n, int k) {
  const Mat<float> A = random_float(m, k, 1), B = random_float(k, n, 2), C0 = random_float(m, n, 3);
  const RowMat<float> Ar = A, Br = B;
  const Mat<double> ab = A.cast<double>() * B.cast<double>();
  const Mat<double> ref = C0.cast<double>() + ab;
  // Wider buffers, used through blocks: an outer stride larger than the rows.
  Mat<float> Aw = random_float(m + 5, k, 4), Cw = random_float(m + 3, n, 5);
  Aw.topRows(m) = A;
  Cw.topRows(m) = C0;

  Mat<float> c2 = C0;
  add_product<float>(c2, Ar, Br);
  EXPECT_LT(scaled_error(c2, ref, A, B), 1e-6);
  RowMat<float> c3 = C0;
  add_product<float>(c3, Aw.topRows(m), Br);
  EXPECT_LT(scaled_error(c3, ref, A, B), 1e-6);
  add_product<float>(Cw.topRows(m), Ar, B);
  EXPECT_LT(scaled_error(Cw.topRows(m), ref, A, B), 1e-6);
  // Transposed operands, as the backward pass passes W' and H'.
  const Mat<float> At = A.transpose(), Bt = B.transpose();
  Mat<float> c4 = C0;
  add_product<float>(c4, At.transpose(), Bt.transpose());
  EXPECT_LT(scaled_error(c4, ref, A, B), 1e-6);
  Mat<float> c5 = random_float(m, n, 6);  // overwritten
  set_product<float>(c5, Ar, B);
  EXPECT_LT(scaled_error(c5, ab, A, B), 1e-6);
  RowMat<float> c6 = random_float(m, n, 7);
  set_product<float>(c6, A, Bt.transpose());
  EXPECT_LT(scaled_error(c6, ab, A, B), 1e-6);
}

// Every layout the layer hands over (column-major, row-major maps, transposes, blocks with an
// outer stride), edge tiles in both directions, depths across the KC block, and C = A B as well
// as C += A B: with the path this machine takes, and with the portable one.
TEST_P(FastGemm, LayerProductsAgreeWithFloat64InEveryLayout) {
  const auto [m, n, k] = GetParam();
  check_every_layout(m, n, k);
  PortablePath portable;
  ASSERT_FALSE(kernel_takes(m, n, k)) << "the portable path could not be forced";
  check_every_layout(m, n, k);
}

TEST_P(FastGemm, KernelAgreesWithFloat64) {
  const auto [m, n, k] = GetParam();
  const Mat<float> A = random_float(m, k, 1), B = random_float(k, n, 2), C0 = random_float(m, n, 3);
  const Mat<double> ref = C0.cast<double>() + A.cast<double>() * B.cast<double>();
  Mat<float> c1 = C0;
  if (!fast_gemm(m, n, k, A.data(), 1, m, B.data(), 1, k, c1.data(), 1, m, true))
    GTEST_SKIP() << "fast_gemm declines here (no AVX-512, or too small a product); the layer's "
                    "products were checked on the portable path";
  EXPECT_LT(scaled_error(c1, ref, A, B), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Shapes, FastGemm,
                         ::testing::Values(Shape{32, 8, 128}, Shape{512, 256, 128},
                                           Shape{15, 300, 40}, Shape{300, 15, 600},
                                           Shape{33, 9, 257}, Shape{100, 70, 7}, Shape{8, 517, 300},
                                           Shape{260, 2050, 20}));

TEST(FastGemm, DeclinesMatrixVectorProducts) {
  const Mat<float> A = random_float(64, 64, 1), x = random_float(64, 1, 2);
  Mat<float> y = Mat<float>::Zero(64, 1);
  EXPECT_FALSE(fast_gemm(64, 1, 64, A.data(), 1, 64, x.data(), 1, 64, y.data(), 1, 64, true));
  EXPECT_TRUE(y.isZero(0));
}

// A packed factor gives the product of the matrix it was packed from, and so does a copy (or the
// copy declines, when its storage lands at another alignment, and Eigen's product is used).
TEST(FastGemm, PackedLhsAndItsCopies) {
  const RowMat<float> A = random_float(96, 40, 1);
  const Mat<float> B = random_float(40, 24, 2);
  const Mat<double> ref = A.cast<double>() * B.cast<double>();
  PackedLhs p;
  // Where the kernel declines, the packed factor stays empty and every product below is Eigen's.
  const bool packed = p.pack(96, 40, 24, A.data(), 40, 1);
  std::vector<PackedLhs> copies(5, p);
  copies.push_back(p);
  for (const PackedLhs& q : copies) {
    Mat<float> c = Mat<float>::Zero(96, 24);
    add_product<float>(c, q, A, B);
    EXPECT_LT(scaled_error(c, ref, A, B), 1e-6);
    Mat<float> d = random_float(96, 24, 3);
    set_product<float>(d, q, A, B);
    EXPECT_LT(scaled_error(d, ref, A, B), 1e-6);
  }
  if (!packed) GTEST_SKIP() << "fast_gemm declines here: only the unpacked fallback was checked";
}

// A whole training pass at a shape where every product of the layer is large enough to take the
// fast path: float against float64, loss, outputs and every gradient.
class FastPathModel : public ::testing::TestWithParam<CellType> {};

void check_training_pass(CellType cell) {
  ModelSpec s;
  s.cell = cell;
  s.input_size = 15;
  s.hidden_sizes = {48, 40};  // the second layer takes the input-gradient product too
  s.output_size = 15;
  SequenceModel<double> md(s, 3);
  SequenceModel<float> mf = md.cast<float>();
  const int T = 7, B = 24;
  const Mat<float> X = random_float(15, T * B, 8), Y = random_float(15, T * B, 9);
  mf.zero_grad();
  md.zero_grad();
  const Mat<float> yf = mf.forward(X, T, B);
  const Mat<double> yd = md.forward(X.cast<double>(), T, B);
  const float Lf = mf.backward(Y);
  const double Ld = md.backward(Y.cast<double>());
  EXPECT_LT((yf.cast<double>() - yd).cwiseAbs().maxCoeff(), 1e-5 * (1 + yd.cwiseAbs().maxCoeff()));
  EXPECT_NEAR(Lf, Ld, 1e-5 * Ld);
  for (const auto& slot : md.parameter_slots()) {
    const auto gd = md.gradients().segment(slot.offset, slot.size());
    const Vec<double> gf = mf.gradients().segment(slot.offset, slot.size()).cast<double>();
    EXPECT_LT((gf - gd).norm(), 1e-5 * (gd.norm() + 1e-6)) << slot.name;
  }
}

TEST_P(FastPathModel, FloatTrainingPassMatchesFloat64) {
  {
    PortablePath portable;
    check_training_pass(GetParam());
  }
  if (!kernel_takes(64, 64, 64))
    GTEST_SKIP() << "fast_gemm declines here: only the portable path was checked";
  check_training_pass(GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllLayers, FastPathModel,
                         ::testing::Values(CellType::Rnn, CellType::Lstm, CellType::Gru));

}  // namespace
