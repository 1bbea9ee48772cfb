#include "io/common/number_format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dkf::io {

namespace {

// 10^0 .. 10^22: every one exact in a double.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr std::uint64_t kPow10Int[] = {1ull,
                                       10ull,
                                       100ull,
                                       1000ull,
                                       10000ull,
                                       100000ull,
                                       1000000ull,
                                       10000000ull,
                                       100000000ull,
                                       1000000000ull,
                                       10000000000ull,
                                       100000000000ull,
                                       1000000000000ull,
                                       10000000000000ull,
                                       100000000000000ull,
                                       1000000000000000ull,
                                       10000000000000000ull,
                                       100000000000000000ull};

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/// The decimal digits of n (at least one) into the end of buf; returns where they start.
char* digits_backward(char* end, std::uint64_t n) {
  char* p = end;
  while (n >= 100) {
    const std::size_t i = static_cast<std::size_t>(n % 100) * 2;
    n /= 100;
    *--p = kDigitPairs[i + 1];
    *--p = kDigitPairs[i];
  }
  if (n >= 10) {
    const std::size_t i = static_cast<std::size_t>(n) * 2;
    *--p = kDigitPairs[i + 1];
    *--p = kDigitPairs[i];
  } else {
    *--p = static_cast<char>('0' + n);
  }
  return p;
}

/// round(y) for y >= 0 (y the rounded product or quotient of a value and a power of ten, within
/// y * 2^-53 of the exact one), if that is certainly the exact value's nearest integer: false
/// near a tie (where the exact value decides and the caller asks fmt) and from 2^52 on.
bool round_certain(double y, std::uint64_t& n) {
  if (!(y < 0x1p52)) return false;
  const double whole = std::floor(y);
  const double d = (y - whole) - 0.5;  // y - whole is exact; the subtraction errs by <= 2^-54
  if (std::fabs(d) <= y * 0x1p-52 + 0x1p-50) return false;
  n = static_cast<std::uint64_t>(whole) + (d > 0.0 ? 1u : 0u);
  return true;
}

/// "{:.Nf}" of v from the exact product; false where fmt must decide.
bool fast_fixed(char*& out, double v, int precision) {
  const double a = std::fabs(v);
  if (!std::isfinite(a) || (a != 0.0 && a < DBL_MIN) || precision < 0 || precision > 17)
    return false;
  std::uint64_t n;
  if (!round_certain(a * kPow10[precision], n)) return false;
  // The digits right-aligned at buf + 32 and left-padded with zeros to at least precision + 1,
  // so that "0.000123" needs no case of its own; then fixed-size copies (no library call and no
  // branch on the lengths, which vary from number to number): what they copy past the digits is
  // overwritten or beyond the end, inside the kFastBytes the caller made room for.
  char buf[64] = {};  // defined bytes even where a copy reads past the digits
  char* const end = buf + 32;
  std::memset(end - 18, '0', 18);
  const char* d = digits_backward(end, n);
  d = std::min(d, static_cast<const char*>(end - (precision + 1)));
  const int whole = static_cast<int>(end - d) - precision;  // 1 .. 17
  char* p = out;
  *p = '-';
  p += std::signbit(v) ? 1 : 0;
  std::memcpy(p, d, 24);
  p += whole;
  if (precision > 0) {
    *p++ = '.';
    std::memcpy(p, d + whole, 24);
    p += precision;
  }
  out = p;
  return true;
}

/// "{:.Ng}" of v (printf's %g: P significant digits, fixed notation for exponents -4 to P-1,
/// trailing zeros removed); false where fmt must decide.
bool fast_general(char*& out, double v, int precision) {
  const double a = std::fabs(v);
  if (!std::isnormal(a) || precision < 1 || precision > 17) return false;
  const int P = precision;
  // The decimal exponent e of a (10^e <= a < 10^(e+1)), from the binary one; corrected below.
  // e2 as std::frexp gives it (a = m 2^e2, 0.5 <= m < 1) for a normal a, read off the bits: frexp
  // is a library call, a tenth of a row's formatting.
  const int e2 = static_cast<int>((std::bit_cast<std::uint64_t>(a) >> 52) & 0x7ff) - 1022;
  int e = static_cast<int>(std::floor((e2 - 1) * 0.30102999566398120));
  std::uint64_t n = 0;
  for (int tries = 0;; ++tries) {
    if (tries > 2) return false;
    const int k = P - 1 - e;  // a * 10^k has P digits before the point
    if (k > 22 || k < -22) return false;
    const double y = k >= 0 ? a * kPow10[k] : a / kPow10[-k];
    if (!round_certain(y, n)) return false;
    if (std::floor(y) >= static_cast<double>(kPow10Int[P])) {
      ++e;  // the estimate was one too low
      continue;
    }
    if (n < kPow10Int[P - 1]) {
      --e;  // one too high
      continue;
    }
    if (n == kPow10Int[P]) {  // 9.99.. rounded up to the next power of ten
      n = kPow10Int[P - 1];
      ++e;
    }
    break;
  }
  // As in fast_fixed: fixed-size copies, with room behind the digits for what they read past them.
  char buf[64] = {};  // defined bytes even where a copy reads past the digits
  char* const end = buf + 32;
  const char* d = digits_backward(end, n);  // exactly P digits
  // Trailing zeros go in either notation.
  int nd = P;
  while (nd > 1 && d[nd - 1] == '0') --nd;
  char* p = out;
  *p = '-';
  p += std::signbit(v) ? 1 : 0;
  if (e >= -4 && e < P) {
    if (e >= 0) {
      const int whole = e + 1;
      std::memcpy(p, d, 24);
      p += whole;
      if (nd > whole) {
        *p++ = '.';
        std::memcpy(p, d + whole, 24);
        p += nd - whole;
      }
    } else {
      std::memcpy(p, "0.000000", 8);  // "0." and the -e - 1 zeros (at most three) after it
      p += 1 - e;
      std::memcpy(p, d, 24);
      p += nd;
    }
  } else {
    *p++ = d[0];
    if (nd > 1) {
      *p++ = '.';
      std::memcpy(p, d + 1, 24);
      p += nd - 1;
    }
    *p++ = 'e';
    *p++ = e < 0 ? '-' : '+';
    const int x = e < 0 ? -e : e;
    if (x >= 100) *p++ = static_cast<char>('0' + x / 100);
    *p++ = static_cast<char>('0' + (x / 10) % 10);
    *p++ = static_cast<char>('0' + x % 10);
  }
  out = p;
  return true;
}

// What a fast path may write at most: sign, 17 digits, point, 17 leading zeros, exponent.
constexpr std::size_t kFastBytes = 48;

}  // namespace

RowWriter::RowWriter(std::string& s, std::size_t expected_bytes) : s_(&s) {
  const std::size_t old = s.size();
  s.resize(old + expected_bytes);
  p_ = s.data() + old;
  end_ = s.data() + s.size();
}

void RowWriter::done() {
  if (!p_) return;
  s_->resize(static_cast<std::size_t>(p_ - s_->data()));
  p_ = end_ = nullptr;
}

void RowWriter::grow(std::size_t n) {
  const std::size_t used = static_cast<std::size_t>(p_ - s_->data());
  // resize() itself grows the capacity geometrically; only what this row may still need is
  // zero-filled.
  s_->resize(used + std::max<std::size_t>(n, 256));
  p_ = s_->data() + used;
  end_ = s_->data() + s_->size();
}

RowWriter& RowWriter::text(std::string_view t) {
  ensure(t.size());
  std::memcpy(p_, t.data(), t.size());
  p_ += t.size();
  return *this;
}

RowWriter& RowWriter::fixed(double v, int precision) {
  ensure(kFastBytes);
  if (fast_fixed(p_, v, precision)) return *this;
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "{:.{}f}", v, precision);
  return text({b.data(), b.size()});
}

RowWriter& RowWriter::general(double v, int precision) {
  ensure(kFastBytes);
  if (fast_general(p_, v, precision)) return *this;
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "{:.{}g}", v, precision);
  return text({b.data(), b.size()});
}

RowWriter& RowWriter::integer(long long v) {
  ensure(24);
  char buf[24];
  char* const end = buf + sizeof buf;
  const std::uint64_t m = v < 0 ? static_cast<std::uint64_t>(0) - static_cast<std::uint64_t>(v)
                                : static_cast<std::uint64_t>(v);
  const char* d = digits_backward(end, m);
  if (v < 0) *p_++ = '-';
  std::memcpy(p_, d, static_cast<std::size_t>(end - d));
  p_ += end - d;
  return *this;
}

}  // namespace dkf::io
