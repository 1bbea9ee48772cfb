#include "learn/gemm.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define DKF_GEMM_AVX512 1
#endif

namespace dkf::learn {

#ifdef DKF_GEMM_AVX512
namespace {
using Index = Eigen::Index;

// MR x NR = 32 x 8: 16 accumulators of 16 floats, enough independent FMA chains to cover the FMA
// latency on both pipes, with the two A vectors and a broadcast still in registers. 32 and 8
// divide the layer's usual shapes (4H, H, batch), so few edge tiles are padded. KC x NR (8 KiB)
// of B stays in L1 while MR x KC panels of A (32 KiB) stream from the MC x KC block (256 KiB) in
// L2 (Goto and van de Geijn 2008, section 6).
constexpr Index MR = 32, NR = 8;
constexpr Index KC = 256, MC = 256, NC = 2048;

Index round_up(Index x, Index to) {
  return (x + to - 1) / to * to;
}

// Packing buffers of this thread, grown to the largest shape seen and then reused: the data-
// parallel replicas run on their own threads, and a warm training step allocates nothing.
float* aligned(std::vector<float>& v, Index n);  // n floats at a 64-byte boundary
struct Buffer {
  std::vector<float> v;
  float* get(Index n) { return aligned(v, n); }
};
thread_local Buffer pack_a, pack_b;

// Eight rows of eight floats in, their columns out: r'[q][i] = r[i][q]. Three rounds: interleave
// pairs of rows (unpack), pairs of those pairs (shuffle), then swap 128-bit halves (permute).
__attribute__((target("avx512f"))) inline void transpose8(__m256 r[8]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
  const __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
  const __m256 u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE);
  const __m256 u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
  r[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
  r[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
  r[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
  r[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
  r[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
  r[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
  r[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
  r[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
}

// A block (mc x kc) as panels of MR rows, each panel k-major: panel[p * MR + r] = A(r, p), the
// rows past mc zero (they give zero products, never written back). Packing is a large share of
// the layer's products (their depth is only H or 4H), so the common layouts are copied a vector
// at a time and a row-major A is transposed eight by eight in registers.
__attribute__((target("avx512f"))) void pack_a_block(Index mc, Index kc, const float* a, Index ars,
                                                     Index acs, float* dst) {
  for (Index i0 = 0; i0 < mc; i0 += MR) {
    const Index mr = std::min(MR, mc - i0);
    float* d = dst + i0 * kc;
    if (ars == 1) {
      const __mmask16 m0 = mr >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << mr) - 1);
      const __mmask16 m1 = mr >= 32   ? __mmask16(0xFFFF)
                           : mr <= 16 ? __mmask16(0)
                                      : __mmask16((1u << (mr - 16)) - 1);
      for (Index p = 0; p < kc; ++p) {
        const float* s = a + i0 + p * acs;
        _mm512_store_ps(d + p * MR, _mm512_maskz_loadu_ps(m0, s));
        _mm512_store_ps(d + p * MR + 16, _mm512_maskz_loadu_ps(m1, s + 16));
      }
      continue;
    }
    Index p0 = 0;
    if (acs == 1 && mr == MR) {
      for (; p0 + 8 <= kc; p0 += 8)
        for (Index g = 0; g < MR; g += 8) {
          __m256 r[8];
          for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(a + (i0 + g + i) * ars + p0);
          transpose8(r);
          for (int q = 0; q < 8; ++q) _mm256_store_ps(d + (p0 + q) * MR + g, r[q]);
        }
    }
    // Row by row: reads along A's rows, writes inside one panel (MR x KC, in L1/L2).
    for (Index r = 0; r < mr; ++r) {
      const float* s = a + (i0 + r) * ars;
      for (Index p = p0; p < kc; ++p) d[p * MR + r] = s[p * acs];
    }
    for (Index r = mr; r < MR; ++r)
      for (Index p = p0; p < kc; ++p) d[p * MR + r] = 0.f;
  }
}

// B block (kc x nc) as panels of NR columns, each panel k-major: panel[p * NR + j] = B(p, j);
// a column-major B is transposed eight by eight.
__attribute__((target("avx512f"))) void pack_b_block(Index kc, Index nc, const float* b, Index brs,
                                                     Index bcs, float* dst) {
  for (Index j0 = 0; j0 < nc; j0 += NR) {
    const Index nr = std::min(NR, nc - j0);
    float* d = dst + j0 * kc;
    if (bcs == 1) {
      for (Index p = 0; p < kc; ++p) {
        const float* s = b + p * brs + j0;
        if (nr == NR) {
          _mm256_store_ps(d + p * NR, _mm256_loadu_ps(s));
        } else {
          Index j = 0;
          for (; j < nr; ++j) d[p * NR + j] = s[j];
          for (; j < NR; ++j) d[p * NR + j] = 0.f;
        }
      }
      continue;
    }
    Index p0 = 0;
    if (brs == 1 && nr == NR) {
      for (; p0 + 8 <= kc; p0 += 8) {
        __m256 r[8];
        for (int j = 0; j < 8; ++j) r[j] = _mm256_loadu_ps(b + (j0 + j) * bcs + p0);
        transpose8(r);
        for (int q = 0; q < 8; ++q) _mm256_store_ps(d + (p0 + q) * NR, r[q]);
      }
    }
    for (Index j = 0; j < nr; ++j) {
      const float* s = b + (j0 + j) * bcs;
      for (Index p = p0; p < kc; ++p) d[p * NR + j] = s[p * brs];
    }
    for (Index j = nr; j < NR; ++j)
      for (Index p = p0; p < kc; ++p) d[p * NR + j] = 0.f;
  }
}

// C(mr x nr tile) (+)= A panel * B panel, or C = bias + A B with `bias` (the tile's rows of a
// vector added to every column; C's columns contiguous). Every accumulator index is a constant
// after unrolling, so the 16 accumulators stay in registers; the edge tile's rows are masked, its
// columns skipped.
__attribute__((target("avx512f"))) void kernel(Index kc, const float* a, const float* b, float* c,
                                               Index crs, Index ccs, Index mr, Index nr,
                                               bool overwrite, const float* bias) {
  __m512 c0[NR], c1[NR];
  if (bias) {
    const __mmask16 m0 = mr >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << mr) - 1);
    const __mmask16 m1 = mr >= 32   ? __mmask16(0xFFFF)
                         : mr <= 16 ? __mmask16(0)
                                    : __mmask16((1u << (mr - 16)) - 1);
    const __m512 b0 = _mm512_maskz_loadu_ps(m0, bias), b1 = _mm512_maskz_loadu_ps(m1, bias + 16);
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) c0[j] = b0, c1[j] = b1;
  } else {
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) c0[j] = c1[j] = _mm512_setzero_ps();
  }
#pragma GCC unroll 2
  for (Index p = 0; p < kc; ++p) {
    const __m512 a0 = _mm512_load_ps(a + p * MR), a1 = _mm512_load_ps(a + p * MR + 16);
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      const __m512 bj = _mm512_set1_ps(b[p * NR + j]);
      c0[j] = _mm512_fmadd_ps(a0, bj, c0[j]);
      c1[j] = _mm512_fmadd_ps(a1, bj, c1[j]);
    }
  }
  if (crs == 1) {
    const __mmask16 m0 = mr >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << mr) - 1);
    const __mmask16 m1 = mr >= 32   ? __mmask16(0xFFFF)
                         : mr <= 16 ? __mmask16(0)
                                    : __mmask16((1u << (mr - 16)) - 1);
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      if (j >= nr) break;
      float* col = c + j * ccs;
      if (overwrite) {
        _mm512_mask_storeu_ps(col, m0, c0[j]);
        _mm512_mask_storeu_ps(col + 16, m1, c1[j]);
      } else {
        _mm512_mask_storeu_ps(col, m0, _mm512_add_ps(_mm512_maskz_loadu_ps(m0, col), c0[j]));
        _mm512_mask_storeu_ps(col + 16, m1,
                              _mm512_add_ps(_mm512_maskz_loadu_ps(m1, col + 16), c1[j]));
      }
    }
  } else {
    alignas(64) float t[MR * NR];
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      _mm512_store_ps(t + j * MR, c0[j]);
      _mm512_store_ps(t + j * MR + 16, c1[j]);
    }
    for (Index j = 0; j < nr; ++j)
      for (Index i = 0; i < mr; ++i) {
        float& x = c[i * crs + j * ccs];
        x = overwrite ? t[j * MR + i] : x + t[j * MR + i];
      }
  }
}

// With `packed` (pack_lhs's layout: block (pc, ic) at pc * round_up(m, MR) + ic * kc), A is not
// packed again.
void gemm(Index m, Index n, Index k, const float* a, Index ars, Index acs, const float* b,
          Index brs, Index bcs, float* c, Index crs, Index ccs, bool accumulate,
          const float* packed = nullptr, const float* row_bias = nullptr) {
  float* pb = pack_b.get(round_up(std::min(n, NC), NR) * std::min(k, KC));
  float* pa = packed ? nullptr : pack_a.get(round_up(std::min(m, MC), MR) * std::min(k, KC));
  for (Index jc = 0; jc < n; jc += NC) {
    const Index nc = std::min(NC, n - jc);
    for (Index pc = 0; pc < k; pc += KC) {
      const Index kc = std::min(KC, k - pc);
      pack_b_block(kc, nc, b + pc * brs + jc * bcs, brs, bcs, pb);
      const bool overwrite = !accumulate && pc == 0;
      for (Index ic = 0; ic < m; ic += MC) {
        const Index mc = std::min(MC, m - ic);
        const float* ap = pa;
        if (packed)
          ap = packed + pc * round_up(m, MR) + ic * kc;
        else
          pack_a_block(mc, kc, a + ic * ars + pc * acs, ars, acs, pa);
        for (Index jr = 0; jr < nc; jr += NR)
          for (Index ir = 0; ir < mc; ir += MR)
            kernel(kc, ap + ir * kc, pb + jr * kc, c + (ic + ir) * crs + (jc + jr) * ccs, crs, ccs,
                   std::min(MR, mc - ir), std::min(NR, nc - jr), overwrite,
                   overwrite && row_bias ? row_bias + ic + ir : nullptr);
      }
    }
  }
}

float* aligned(std::vector<float>& v, Index n) {
  if (Index(v.size()) < n + 16) v.resize(std::size_t(n + 16));
  const auto p = reinterpret_cast<std::uintptr_t>(v.data());
  return reinterpret_cast<float*>((p + 63) & ~std::uintptr_t(63));
}

bool has_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}
}  // namespace
#endif

namespace {
// Matrix-vector products (the streaming step) and tiny ones stay with Eigen, whose kernels for
// them carry no packing. Eigen splits a product over its threads when it is allowed more than one
// and is not already inside a parallel region (the data-parallel replicas); this kernel has one
// thread.
bool worth_it(Eigen::Index m, Eigen::Index n, Eigen::Index k) {
#ifdef DKF_GEMM_AVX512
  if (m < 8 || n < 8 || k < 1 || double(m) * double(n) * double(k) < 32768.0) return false;
  if (!has_avx512()) return false;
  return Eigen::nbThreads() == 1 || omp_in_parallel();
#else
  (void)m, (void)n, (void)k;
  return false;
#endif
}
}  // namespace

bool fast_gemm(Eigen::Index m, Eigen::Index n, Eigen::Index k, const float* a, Eigen::Index ars,
               Eigen::Index acs, const float* b, Eigen::Index brs, Eigen::Index bcs, float* c,
               Eigen::Index crs, Eigen::Index ccs, bool accumulate) {
  if (!worth_it(m, n, k)) return false;
#ifdef DKF_GEMM_AVX512
  // C = A B or C' = B' A': the orientation with less zero padding in the edge tiles, and with
  // C's columns contiguous (a vector write-back) where that costs no more.
  const auto cost = [](Index rows, Index cols, bool contiguous) {
    return double(round_up(rows, MR)) * double(round_up(cols, NR)) * (contiguous ? 1.0 : 1.15);
  };
  if (cost(n, m, ccs == 1) < cost(m, n, crs == 1))
    gemm(n, m, k, b, bcs, brs, a, acs, ars, c, ccs, crs, accumulate);
  else
    gemm(m, n, k, a, ars, acs, b, brs, bcs, c, crs, ccs, accumulate);
  return true;
#else
  (void)a, (void)ars, (void)acs, (void)b, (void)brs, (void)bcs, (void)c, (void)crs, (void)ccs;
  (void)accumulate;
  return false;
#endif
}

bool fast_gemm_bias(Eigen::Index m, Eigen::Index n, Eigen::Index k, const float* a,
                    Eigen::Index ars, Eigen::Index acs, const float* b, Eigen::Index brs,
                    Eigen::Index bcs, float* c, Eigen::Index ccs, const float* bias) {
  if (!worth_it(m, n, k)) return false;
#ifdef DKF_GEMM_AVX512
  gemm(m, n, k, a, ars, acs, b, brs, bcs, c, 1, ccs, false, nullptr, bias);
  return true;
#else
  (void)a, (void)ars, (void)acs, (void)b, (void)brs, (void)bcs, (void)c, (void)ccs, (void)bias;
  return false;
#endif
}

bool PackedLhs::pack(Eigen::Index m, Eigen::Index k, Eigen::Index n, const float* a,
                     Eigen::Index ars, Eigen::Index acs) {
  m_ = k_ = 0;
  if (!worth_it(m, n, k)) return false;
#ifdef DKF_GEMM_AVX512
  float* d = aligned(buf_, round_up(m, MR) * k);
  // Where the aligned panels start, in the buffer's last element (past them: aligned() keeps 16
  // spare): a copy of this object finds them at the same offset, and declines when its storage has
  // another alignment.
  buf_.back() = float(d - buf_.data());
  for (Index pc = 0; pc < k; pc += KC) {
    const Index kc = std::min(KC, k - pc);
    for (Index ic = 0; ic < m; ic += MC)
      pack_a_block(std::min(MC, m - ic), kc, a + ic * ars + pc * acs, ars, acs,
                   d + pc * round_up(m, MR) + ic * kc);
  }
  m_ = m, k_ = k;
  return true;
#else
  (void)a, (void)ars, (void)acs;
  return false;
#endif
}

bool PackedLhs::multiply(Eigen::Index n, const float* b, Eigen::Index brs, Eigen::Index bcs,
                         float* c, Eigen::Index crs, Eigen::Index ccs, bool accumulate) const {
  if (m_ == 0 || crs != 1 || !worth_it(m_, n, k_)) return false;
#ifdef DKF_GEMM_AVX512
  const float* d = buf_.data() + Index(buf_.back());
  if (reinterpret_cast<std::uintptr_t>(d) % 64 != 0) return false;
  gemm(m_, n, k_, nullptr, 0, 0, b, brs, bcs, c, crs, ccs, accumulate, d);
  return true;
#else
  (void)b, (void)brs, (void)bcs, (void)c, (void)ccs, (void)accumulate;
  return false;
#endif
}

}  // namespace dkf::learn
