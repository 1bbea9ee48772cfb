#include "eval/dataset_window.hpp"

#include <fmt/format.h>

#include "common/error.hpp"

namespace dkf::eval {

Dataset slice_dataset(const Dataset& ds, double t_begin_s, double t_end_s,
                      const std::string& what) {
  if (!(t_end_s > t_begin_s))
    throw InputError(fmt::format("{}: the window's end {} s must be after its start {} s", what,
                                 t_end_s, t_begin_s));
  Dataset out = ds;
  const auto inside = [&](double t) { return t >= t_begin_s && t < t_end_s; };
  std::erase_if(out.imu, [&](const ImuSample& s) { return !inside(s.t_s); });
  std::erase_if(out.gnss, [&](const GnssFix& f) { return !inside(f.t_s); });
  out.reference.clear();
  for (std::size_t i = 0; i < ds.reference.size(); ++i) {
    const bool next_inside = i + 1 < ds.reference.size() && ds.reference[i + 1].t_s >= t_begin_s;
    const bool prev_inside = i > 0 && ds.reference[i - 1].t_s < t_end_s;
    if (inside(ds.reference[i].t_s) || (ds.reference[i].t_s < t_begin_s && next_inside) ||
        (ds.reference[i].t_s >= t_end_s && prev_inside))
      out.reference.push_back(ds.reference[i]);
  }
  if (out.imu.size() < 2)
    throw InputError(
        fmt::format("{}: fewer than 2 IMU records in [{}, {}) s", what, t_begin_s, t_end_s));
  return out;
}

}  // namespace dkf::eval
