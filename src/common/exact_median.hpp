#pragma once
// The median of a stream of values without keeping the stream: a count per distinct value. Memory
// grows with the number of distinct values, not with the stream: time steps of a logger are a few
// thousand distinct doubles however long the drive (jitter times the clock's resolution).
#include <algorithm>
#include <cstddef>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dkf {

class ExactMedian {
 public:
  // A hash map, sorted once when the median is asked for: add() runs for every record of the
  // planning pass and the time screening (three or four per record), where a std::map's tree walk
  // over a few thousand keys cost several percent of a whole run's CPU time.
  void add(double x) {
    ++counts_[x];
    ++n_;
  }
  std::size_t size() const { return n_; }
  std::size_t distinct() const { return counts_.size(); }
  /// The element at sorted position size() / 2 (what std::nth_element at size() / 2 gives on the
  /// whole vector); 0 when empty. -0.0 and 0.0 count as one value (they compare equal).
  double value() const {
    std::vector<std::pair<double, std::size_t>> sorted(counts_.begin(), counts_.end());
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t seen = 0;
    const std::size_t k = n_ / 2;
    for (const auto& [x, c] : sorted) {
      seen += c;
      if (seen > k) return x;
    }
    return 0.0;
  }

 private:
  std::unordered_map<double, std::size_t> counts_;
  std::size_t n_ = 0;
};

}  // namespace dkf
