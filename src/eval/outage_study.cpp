#include "eval/outage_study.hpp"

#include <algorithm>
#include <map>

#include "eval/statistics.hpp"

namespace dkf::eval {

std::vector<filter::Outage> plan_outages(const std::vector<double>& lengths_s, int per_length,
                                         double t_first_s, double t_last_s,
                                         const filter::TimeReport& gaps, double margin_s) {
  std::vector<filter::Outage> out;
  for (double len : lengths_s) {
    // Candidate starts every 0.5 s; keep the ones clear of gaps, then take per_length evenly
    // spaced.
    std::vector<double> ok;
    for (double s = t_first_s; s + len <= t_last_s; s += 0.5) {
      bool clear = true;
      for (const auto& e : gaps.events) {
        if (e.kind != filter::TimeEvent::Kind::kGap) continue;
        const double g0 = e.t_s - e.dt_s, g1 = e.t_s;
        if (g1 > s - margin_s && g0 < s + len + margin_s) clear = false;
      }
      if (clear) ok.push_back(s);
    }
    if (ok.empty()) continue;
    const int n = std::min<int>(per_length, static_cast<int>(ok.size()));
    for (int i = 0; i < n; ++i) {
      const std::size_t idx =
          n == 1 ? 0
                 : static_cast<std::size_t>(std::llround(
                       static_cast<double>(i) * static_cast<double>(ok.size() - 1) / (n - 1)));
      out.push_back({ok[idx], len});
    }
  }
  return out;
}

std::vector<OutageSummary> summarize_outages(const std::vector<OutageResult>& results) {
  std::map<double, std::vector<double>> by_len;
  for (const auto& r : results) by_len[r.window.length_s].push_back(r.horiz_end_m);
  std::vector<OutageSummary> out;
  for (const auto& [len, v] : by_len)
    out.push_back({len, v.size(), median(v), mean(v), percentile(v, 95.0),
                   *std::max_element(v.begin(), v.end())});
  return out;
}

}  // namespace dkf::eval
