#pragma once
// The median of a stream of values without keeping the stream: a count per distinct value. Memory
// grows with the number of distinct values, not with the stream: time steps of a logger are a few
// thousand distinct doubles however long the drive (jitter times the clock's resolution).
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace dkf {

class ExactMedian {
 public:
  /// Counted in an open-addressing table keyed by the value's bits, sorted only when the median is
  /// asked for: every IMU epoch adds one value, and KITTI's 48k time steps are 2.6k distinct
  /// doubles, for which a std::map took about 40 ns an add (a sorted array 50) and this about 6.
  void add(double x) {
    ++n_;
    if (x == 0.0) x = 0.0;  // -0 and +0 are one value, as for the comparisons of nth_element
    const std::uint64_t key = std::bit_cast<std::uint64_t>(x);
    if (2 * (used_ + 1) > slots_.size()) grow();
    std::size_t i = slot_of(key);
    while (slots_[i].count != 0 && slots_[i].key != key) i = (i + 1) & (slots_.size() - 1);
    if (slots_[i].count == 0) {
      slots_[i].key = key;
      ++used_;
    }
    ++slots_[i].count;
  }
  std::size_t size() const { return n_; }
  std::size_t distinct() const { return used_; }
  /// The element at sorted position size() / 2 (what std::nth_element at size() / 2 gives on the
  /// whole vector); 0 when empty.
  double value() const {
    std::vector<std::pair<double, std::size_t>> sorted;
    sorted.reserve(used_);
    for (const Slot& s : slots_)
      if (s.count != 0) sorted.emplace_back(std::bit_cast<double>(s.key), s.count);
    std::sort(sorted.begin(), sorted.end());
    std::size_t seen = 0;
    const std::size_t k = n_ / 2;
    for (const auto& [x, c] : sorted) {
      seen += c;
      if (seen > k) return x;
    }
    return 0.0;
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::size_t count = 0;  ///< 0: empty
  };
  std::size_t slot_of(std::uint64_t key) const {
    // Fibonacci hashing: the low bits of nearby doubles differ least, so mix them into the top.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : old.size() * 2, Slot{});
    shift_ = 64 - std::countr_zero(slots_.size());
    for (const Slot& s : old) {
      if (s.count == 0) continue;
      std::size_t i = slot_of(s.key);
      while (slots_[i].count != 0) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  int shift_ = 64;
  std::size_t used_ = 0;
  std::size_t n_ = 0;
};

}  // namespace dkf
