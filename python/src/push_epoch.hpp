#pragma once
// The push API's results (filter_push.cpp): one epoch as a dkf.Epoch, many as NumPy arrays named as
// EkfResult's attributes.
#include <array>
#include <cstddef>

#include "bindings.hpp"
#include "common/units.hpp"
#include "filter/epoch_record.hpp"

namespace dkf::python {

/// One closed epoch, converted on access (a notebook loop reads a few fields of each).
struct Epoch {
  filter::EpochRecord rec;
};

/// The per-epoch arrays of feed_imu_array, named as EkfResult's attributes.
class EpochTable {
 public:
  explicit EpochTable(std::size_t n)
      : t_(new_column(n)),
        lat_(new_column(n)),
        lon_(new_column(n)),
        h_(new_column(n)),
        nis_(new_column(n)),
        v_(new_table(n, 3)),
        rpy_(new_table(n, 3)),
        ba_(new_table(n, 3)),
        bg_(new_table(n, 3)),
        innov_(new_table(n, 3)),
        innov_sigma_(new_table(n, 3)),
        sigma_(new_table(n, 15)),
        due_(static_cast<py::ssize_t>(n)),
        used_(static_cast<py::ssize_t>(n)),
        rejected_(static_cast<py::ssize_t>(n)),
        outage_(static_cast<py::ssize_t>(n)) {
    // Raw pointers taken with the GIL held, so that rows can be written without it.
    p_ = {t_.mutable_data(),     lat_.mutable_data(),         lon_.mutable_data(),
          h_.mutable_data(),     nis_.mutable_data(),         v_.mutable_data(),
          rpy_.mutable_data(),   ba_.mutable_data(),          bg_.mutable_data(),
          innov_.mutable_data(), innov_sigma_.mutable_data(), sigma_.mutable_data()};
    f_ = {due_.mutable_data(), used_.mutable_data(), rejected_.mutable_data(),
          outage_.mutable_data()};
  }

  void set(std::size_t i, const filter::EpochRecord& r) {
    p_[0][i] = r.t_s;
    p_[1][i] = r.nav.lat_rad * units::kRadToDeg;
    p_[2][i] = r.nav.lon_rad * units::kRadToDeg;
    p_[3][i] = r.nav.h_m;
    p_[4][i] = r.nis;
    put(p_[5], 3, i, 0, r.nav.v_n);
    put(p_[6], 3, i, 0, r.nav.rpy() * units::kRadToDeg);
    put(p_[7], 3, i, 0, r.bias.b_acc_b);
    put(p_[8], 3, i, 0, r.bias.b_gyro_b);
    put(p_[9], 3, i, 0, r.gnss_innovation_m);
    put(p_[10], 3, i, 0, r.gnss_innovation_sigma_m);
    put(p_[11], 15, i, 0, r.sigma);
    f_[0][i] = r.gnss_due;
    f_[1][i] = r.gnss_used;
    f_[2][i] = r.gnss_rejected;
    f_[3][i] = r.in_outage;
  }

  py::dict to_dict() const {
    py::dict d;
    d["t_s"] = t_, d["lat_deg"] = lat_, d["lon_deg"] = lon_, d["h_m"] = h_;
    d["v_ned_mps"] = v_, d["rpy_deg"] = rpy_, d["bias_acc_mps2"] = ba_;
    d["bias_gyro_radps"] = bg_, d["sigma"] = sigma_, d["nis"] = nis_;
    d["gnss_innovation_m"] = innov_, d["gnss_innovation_sigma_m"] = innov_sigma_;
    d["gnss_due"] = due_, d["gnss_used"] = used_, d["gnss_rejected"] = rejected_;
    d["in_outage"] = outage_;
    return d;
  }

 private:
  py::array_t<double> t_, lat_, lon_, h_, nis_, v_, rpy_, ba_, bg_, innov_, innov_sigma_, sigma_;
  py::array_t<bool> due_, used_, rejected_, outage_;
  std::array<double*, 12> p_{};
  std::array<bool*, 4> f_{};
};

/// Registers dkf.Epoch.
void init_epoch(py::module_& m);

}  // namespace dkf::python
