#pragma once
// The median of a stream of values without keeping the stream: a count per distinct value. Memory
// grows with the number of distinct values, not with the stream: time steps of a logger are a few
// thousand distinct doubles however long the drive (jitter times the clock's resolution).
#include <cstddef>
#include <map>

namespace dkf {

class ExactMedian {
 public:
  void add(double x) {
    ++counts_[x];
    ++n_;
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
  std::map<double, std::size_t> counts_;
  std::size_t n_ = 0;
};

}  // namespace dkf
