#pragma once
// The learn layer's float matrix product on AVX-512, used in place of Eigen's where it pays.
//
// Why not Eigen's: the library is built with AVX-512 off (GCC 12 warns inside Eigen's AVX-512
// code, and a target's Eigen objects must agree on the vector width across translation units), so
// Eigen's float kernel runs 8 lanes wide; on this project's machines (AMD Zen 5, two 512-bit FMA
// pipes) a 16-lane kernel does twice the work per cycle. This one is selected at run time, touches
// no Eigen object, and packs into buffers it keeps, so a warm training step allocates nothing at
// any shape. The structure is the textbook one (Goto and van de Geijn, "Anatomy of
// high-performance matrix multiplication", ACM TOMS 34(3), 2008): B packed in blocks of KC x NC,
// A in blocks of MC x KC, a register-blocked MR x NR micro-kernel over packed panels.
#include <type_traits>
#include <vector>

#include "learn/types.hpp"

namespace dkf::learn {

/// C (m x n) += A (m x k) B (k x n), or C = A B when `accumulate` is false, in float. Element
/// (i, j) of a matrix X is X[i * rs + j * cs]. Returns false, having done nothing, when the
/// machine lacks AVX-512, the product is too small to gain (a matrix-vector product), or Eigen may
/// use several threads for it (set_num_threads() outside a parallel region); the caller then uses
/// Eigen.
bool fast_gemm(Eigen::Index m, Eigen::Index n, Eigen::Index k, const float* a, Eigen::Index ars,
               Eigen::Index acs, const float* b, Eigen::Index brs, Eigen::Index bcs, float* c,
               Eigen::Index crs, Eigen::Index ccs, bool accumulate);

/// C = A B + bias 1' (bias, m values, added to every column; C column-major with column stride
/// ccs), as fast_gemm. The bias costs no pass over C of its own.
bool fast_gemm_bias(Eigen::Index m, Eigen::Index n, Eigen::Index k, const float* a,
                    Eigen::Index ars, Eigen::Index acs, const float* b, Eigen::Index brs,
                    Eigen::Index bcs, float* c, Eigen::Index ccs, const float* bias);

/// A left-hand factor packed once for several products with it: the recurrent weights, multiplied
/// at every time step of a sequence. Copies keep their packing.
class PackedLhs {
 public:
  /// Packs A (m x k) for products with n columns; false (and empty) where fast_gemm would decline.
  bool pack(Eigen::Index m, Eigen::Index k, Eigen::Index n, const float* a, Eigen::Index ars,
            Eigen::Index acs);
  /// C (m x n, columns contiguous) (+)= A B as fast_gemm; false, having done nothing, when empty
  /// or when fast_gemm would decline.
  bool multiply(Eigen::Index n, const float* b, Eigen::Index brs, Eigen::Index bcs, float* c,
                Eigen::Index crs, Eigen::Index ccs, bool accumulate) const;
  void clear() { m_ = k_ = 0; }

 private:
  std::vector<float> buf_;
  Eigen::Index m_ = 0, k_ = 0;
};

namespace detail {
template <class E>
Eigen::Index row_stride(const E& e) {
  return E::IsRowMajor ? e.outerStride() : e.innerStride();
}
template <class E>
Eigen::Index col_stride(const E& e) {
  return E::IsRowMajor ? e.innerStride() : e.outerStride();
}
template <class S, class Dst, class L, class R>
bool fast_product(Dst& dst, const L& lhs, const R& rhs, bool accumulate) {
  if constexpr (std::is_same_v<S, float>)
    return fast_gemm(dst.rows(), dst.cols(), lhs.cols(), lhs.data(), row_stride(lhs),
                     col_stride(lhs), rhs.data(), row_stride(rhs), col_stride(rhs), dst.data(),
                     row_stride(dst), col_stride(dst), accumulate);
  return false;
}
}  // namespace detail

/// dst = lhs * rhs + bias, the vector added to every column; dst column-major.
template <class S, class Dst, class L, class R, class V>
void set_product_plus_bias(Dst&& dst, const L& lhs, const R& rhs, const V& bias) {
  if constexpr (std::is_same_v<S, float>)
    if (detail::row_stride(dst) == 1 &&
        fast_gemm_bias(dst.rows(), dst.cols(), lhs.cols(), lhs.data(), detail::row_stride(lhs),
                       detail::col_stride(lhs), rhs.data(), detail::row_stride(rhs),
                       detail::col_stride(rhs), dst.data(), detail::col_stride(dst), bias.data()))
      return;
  // Column by column: Eigen's replicate() is a scalar loop.
  for (Eigen::Index j = 0; j < dst.cols(); ++j) dst.col(j) = bias;
  dst.noalias() += lhs * rhs;
}

/// Packs lhs for later add_product(dst, packed, lhs, rhs) calls with n columns; float only.
template <class S, class L>
void pack_lhs(PackedLhs& p, const L& lhs, Eigen::Index n) {
  if constexpr (std::is_same_v<S, float>)
    p.pack(lhs.rows(), lhs.cols(), n, lhs.data(), detail::row_stride(lhs), detail::col_stride(lhs));
  else
    p.clear();
}

/// dst += lhs * rhs with lhs as packed by pack_lhs (Eigen's product when it was not).
template <class S, class Dst, class L, class R>
void add_product(Dst&& dst, const PackedLhs& packed, const L& lhs, const R& rhs) {
  if constexpr (std::is_same_v<S, float>)
    if (packed.multiply(dst.cols(), rhs.data(), detail::row_stride(rhs), detail::col_stride(rhs),
                        dst.data(), detail::row_stride(dst), detail::col_stride(dst), true))
      return;
  dst.noalias() += lhs * rhs;
}

/// dst = lhs * rhs, as add_product with a packed lhs.
template <class S, class Dst, class L, class R>
void set_product(Dst&& dst, const PackedLhs& packed, const L& lhs, const R& rhs) {
  if constexpr (std::is_same_v<S, float>)
    if (packed.multiply(dst.cols(), rhs.data(), detail::row_stride(rhs), detail::col_stride(rhs),
                        dst.data(), detail::row_stride(dst), detail::col_stride(dst), false))
      return;
  dst.noalias() = lhs * rhs;
}

/// dst += lhs * rhs for direct-access Eigen expressions (matrices, maps, blocks, transposes).
template <class S, class Dst, class L, class R>
void add_product(Dst&& dst, const L& lhs, const R& rhs) {
  if (!detail::fast_product<S>(dst, lhs, rhs, true)) dst.noalias() += lhs * rhs;
}

/// dst = lhs * rhs, as add_product.
template <class S, class Dst, class L, class R>
void set_product(Dst&& dst, const L& lhs, const R& rhs) {
  if (!detail::fast_product<S>(dst, lhs, rhs, false)) dst.noalias() = lhs * rhs;
}

}  // namespace dkf::learn
