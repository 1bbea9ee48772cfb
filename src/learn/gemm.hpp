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
