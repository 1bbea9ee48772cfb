// The simulator (as `dkf simulate`): a drive with exact truth, returned as a Dataset.
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "app/config/profile_reader.hpp"
#include "bindings.hpp"
#include "common/error.hpp"
#include "sim/simulate.hpp"

namespace dkf::python {

void init_sim(py::module_& m) {
  m.def(
      "simulate",
      [](const std::filesystem::path& config, std::optional<long long> seed,
         std::optional<double> duration_s, bool hidden) -> py::object {
        sim::SimResult r;
        {
          py::gil_scoped_release nogil;
          sim::SimConfig cfg = app::load_sim_config(config);
          if (seed) {
            if (*seed < 0) throw InputError("simulate: seed: must not be negative");
            cfg.seed = static_cast<std::uint64_t>(*seed);
          }
          if (duration_s) {
            if (!(*duration_s > 0.0)) throw InputError("simulate: duration_s: must be positive");
            cfg.duration_s = *duration_s;
          }
          r = sim::simulate(cfg);
        }
        auto ds = std::make_shared<Dataset>(std::move(r.data));
        if (!hidden) return py::cast(ds);
        auto tr = new_table(r.trace.size(), 8);
        double* d = tr.mutable_data();
        for (std::size_t i = 0; i < r.trace.size(); ++i) {
          d[i * 8] = r.trace[i].t_s;
          put(d, 8, i, 1, r.trace[i].b_gyro_b);
          put(d, 8, i, 4, r.trace[i].b_acc_b);
          d[i * 8 + 7] = r.trace[i].temperature_C;
        }
        return py::make_tuple(ds, tr);
      },
      py::arg("config"), py::kw_only(), py::arg("seed") = py::none(),
      py::arg("duration_s") = py::none(), py::arg("hidden") = false,
      "Simulates a drive from a simulation configuration (config/sim/*.yaml, docs/simulator.md) "
      "and returns it as a Dataset whose reference is the exact truth. seed / duration_s override "
      "the configuration's. hidden=True returns (dataset, hidden) with hidden an N x 8 array per "
      "IMU record: t_s, true gyro bias xyz (rad/s), true accel bias xyz (m/s^2), temperature_C "
      "(NaN without a thermal model).");
}

}  // namespace dkf::python
