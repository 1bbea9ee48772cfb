#pragma once
// The median of a stream of values without keeping the stream: a count per distinct value. Memory
// grows with the number of distinct values, not with the stream: time steps of a logger are a few
// thousand distinct doubles however long the drive (jitter times the clock's resolution).
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace dkf {

class ExactMedian {
 public:
  /// A sorted array with the last hit remembered rather than a std::map: every IMU epoch adds one
  /// value, nearly always one seen before, often the previous one; a tree lookup per epoch was 3 %
  /// of a whole dkf ekf run, and 48 bytes a value against 16.
  void add(double x) {
    ++n_;
    if (hint_ < counts_.size() && counts_[hint_].first == x) {
      ++counts_[hint_].second;
      return;
    }
    const auto it = std::lower_bound(counts_.begin(), counts_.end(), x,
                                     [](const Entry& e, double v) { return e.first < v; });
    hint_ = static_cast<std::size_t>(it - counts_.begin());
    if (it != counts_.end() && it->first == x) {
      ++it->second;
    } else {
      counts_.insert(it, Entry{x, 1});  // rare: a value not seen before
    }
  }
  std::size_t size() const { return n_; }
  std::size_t distinct() const { return counts_.size(); }
  /// The element at sorted position size() / 2 (what std::nth_element at size() / 2 gives on the
  /// whole vector); 0 when empty.
  double value() const {
    std::size_t seen = 0;
    const std::size_t k = n_ / 2;
    for (const auto& [x, c] : counts_) {
      seen += c;
      if (seen > k) return x;
    }
    return 0.0;
  }

 private:
  using Entry = std::pair<double, std::size_t>;
  std::vector<Entry> counts_;
  std::size_t hint_ = 0;
  std::size_t n_ = 0;
};

}  // namespace dkf
