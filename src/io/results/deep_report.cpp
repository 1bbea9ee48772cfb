#include "io/results/deep_report.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "io/common/atomic_file.hpp"
#include "io/model/model_file.hpp"

namespace dkf::io {

namespace {

std::string describe(const deep::Variant& v) {
  const auto& m = v.model;
  std::string h;
  for (int x : m.hidden_sizes) {
    if (!h.empty()) h += 'x';
    h += std::to_string(x);
  }
  return fmt::format(
      "{} {} T={} {} inputs={} target={} outputs={} targets_from={} {} lr={} batch={}", v.name,
      learn::to_string(m.cell), m.sequence_length, h, deep::to_string(v.features.inputs),
      deep::to_string(v.features.target), deep::to_string(v.features.outputs),
      deep::to_string(v.features.targets_from), learn::to_string(m.loss),
      m.trainer.optimizer.learning_rate, m.trainer.batch_size);
}

const eval::OutageSummary* find(const std::vector<eval::OutageSummary>& v, double len) {
  for (const auto& s : v)
    if (s.length_s == len) return &s;
  return nullptr;
}

}  // namespace

std::string deep_summary_text(const deep::DeepJobResult& r, const std::string& dataset) {
  std::string s = fmt::format("# Deep EKF against EKF on {}\n\n", dataset);
  s += fmt::format(
      "Training on t < {:.1f} s (its last part for validation), testing on {:.1f} .. {:.1f} s.\n\n",
      r.t_split_s, r.t_split_s, r.t_end_s);
  s += "## Experiment 1: the paper's protocol (one step ahead, from posteriors computed with "
       "GNSS)\n\n";
  s += "RMSE of the predicted position correction x+ on the test part (the EKF predicts a zero "
       "correction: with\n"
       "closed-loop feedback its prior is zero). The paper reports 0.0114 m (EKF) and 0.0100 m "
       "(deep EKF).\n\n";
  s += "| variant | EKF (m) | deep EKF (m) | training (s) | epochs | best val loss "
       "|\n|---|---|---|---|---|---|\n";
  for (const auto& v : r.variants)
    s += fmt::format("| {} | {:.4f} | {:.4f} | {:.1f} | {} | {:.4g} |\n", v.variant.name,
                     v.one_step.rmse_ekf_m, v.one_step.rmse_dkf_m, v.training.seconds,
                     v.training.history.history.size(), v.training.history.best_val_loss);
  s += "\n## Experiment 2: GNSS outages on the test part (the model runs on its own "
       "predictions)\n\n";
  s += "Horizontal error at the outage end, median / mean / 95th percentile (m).\n\n| filter |";
  for (const auto& e : r.ekf_summary) s += fmt::format(" {:.0f} s |", e.length_s);
  s += "\n|---|";
  for (std::size_t i = 0; i < r.ekf_summary.size(); ++i) s += "---|";
  s += "\n| EKF (prediction only) |";
  for (const auto& e : r.ekf_summary)
    s += fmt::format(" {:.2f} / {:.2f} / {:.2f} ({}) |", e.median_m, e.mean_m, e.p95_m, e.count);
  s += "\n";
  for (const auto& v : r.variants) {
    s += fmt::format("| deep EKF {} |", v.variant.name);
    for (const auto& e : r.ekf_summary) {
      const auto* d = find(v.summary, e.length_s);
      s += d ? fmt::format(" {:.2f} / {:.2f} / {:.2f} ({}) |", d->median_m, d->mean_m, d->p95_m,
                           d->count)
             : " - |";
    }
    s += "\n";
  }
  s += "\nRatio of medians, deep EKF / EKF (below 1: the deep EKF is better):\n\n| variant |";
  for (const auto& e : r.ekf_summary) s += fmt::format(" {:.0f} s |", e.length_s);
  s += "\n|---|";
  for (std::size_t i = 0; i < r.ekf_summary.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& v : r.variants) {
    s += fmt::format("| {} |", v.variant.name);
    for (const auto& e : r.ekf_summary) {
      const auto* d = find(v.summary, e.length_s);
      s += d ? fmt::format(" {:.2f} |", d->median_m / e.median_m) : " - |";
    }
    s += "\n";
  }
  for (const auto& v : r.variants) {
    if (v.em.empty()) continue;
    s += fmt::format(
        "\nExpectation-maximisation, variant {} (iteration 0: trained on the EKF's "
        "posteriors):\n\n",
        v.variant.name);
    s += "| iteration | best val loss | one-step RMSE (m) |";
    for (const auto& e : r.ekf_summary) s += fmt::format(" median {:.0f} s (m) |", e.length_s);
    s += "\n|---|---|---|";
    for (std::size_t i = 0; i < r.ekf_summary.size(); ++i) s += "---|";
    s += "\n";
    for (const auto& it : v.em) {
      s += fmt::format("| {} | {:.4g} | {:.4f} |", it.iteration, it.best_val_loss,
                       it.one_step_rmse_m);
      for (const auto& e : r.ekf_summary) {
        const auto* d = find(it.summary, e.length_s);
        s += d ? fmt::format(" {:.2f} |", d->median_m) : " - |";
      }
      s += "\n";
    }
  }
  s += "\nVariants:\n\n";
  for (const auto& v : r.variants)
    s += fmt::format("- {} ({} training windows, {} validation; {:.1f} us per prediction)\n",
                     describe(v.variant), v.training.train_windows, v.training.val_windows,
                     1e6 * v.seconds_per_prediction);
  return s;
}

void write_deep_report(const std::filesystem::path& dir, const deep::DeepJobResult& r,
                       const std::string& dataset, const std::string& config,
                       const std::string& command_line) {
  nlohmann::json j;
  j["dataset"] = dataset;
  j["config_file"] = config;
  j["command_line"] = command_line;
  j["t_split_s"] = r.t_split_s;
  j["t_end_s"] = r.t_end_s;
  auto summ = [](const std::vector<eval::OutageSummary>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& s : v)
      a.push_back({{"length_s", s.length_s},
                   {"count", s.count},
                   {"median_horiz_end_m", s.median_m},
                   {"mean_horiz_end_m", s.mean_m},
                   {"p95_horiz_end_m", s.p95_m},
                   {"max_horiz_end_m", s.max_m}});
    return a;
  };
  j["ekf"] = {{"outage_study", summ(r.ekf_summary)}};
  std::string outages = "filter,start_s,length_s,horiz_end_m,err3d_end_m,rmse_horiz_m\n";
  for (const auto& o : r.ekf_outages)
    outages += fmt::format("EKF,{:.3f},{:.1f},{:.4f},{:.4f},{:.4f}\n", o.window.start_s,
                           o.window.length_s, o.horiz_end_m, o.err3d_end_m, o.rmse_horiz_m);
  std::string windows = "variant,window_start_s,rmse_ekf_m,rmse_dkf_m\n";
  std::string history = "variant,epoch,train_loss,val_loss,learning_rate,elapsed_s\n";
  std::string curves = "filter,start_s,length_s,t_since_start_s,err_horiz_m\n";
  for (const auto& o : r.ekf_outages)
    for (std::size_t i = 0; i < o.horiz_m.size(); ++i)
      curves += fmt::format("EKF,{:.3f},{:.1f},{:.3f},{:.4f}\n", o.window.start_s,
                            o.window.length_s, o.t_since_start_s[i], o.horiz_m[i]);
  nlohmann::json vars = nlohmann::json::array();
  for (const auto& v : r.variants) {
    const std::string name = v.variant.name;
    vars.push_back({{"name", name},
                    {"description", describe(v.variant)},
                    {"training_seconds", v.training.seconds},
                    {"epochs_run", v.training.history.history.size()},
                    {"best_epoch", v.training.history.best_epoch},
                    {"best_val_loss", v.training.history.best_val_loss},
                    {"train_windows", v.training.train_windows},
                    {"val_windows", v.training.val_windows},
                    {"one_step_rmse_ekf_m", v.one_step.rmse_ekf_m},
                    {"one_step_rmse_dkf_m", v.one_step.rmse_dkf_m},
                    {"seconds_per_prediction", v.seconds_per_prediction},
                    {"outage_study", summ(v.summary)}});
    for (const auto& o : v.outages) {
      outages += fmt::format("{},{:.3f},{:.1f},{:.4f},{:.4f},{:.4f}\n", name, o.window.start_s,
                             o.window.length_s, o.horiz_end_m, o.err3d_end_m, o.rmse_horiz_m);
      for (std::size_t i = 0; i < o.horiz_m.size(); ++i)
        curves += fmt::format("{},{:.3f},{:.1f},{:.3f},{:.4f}\n", name, o.window.start_s,
                              o.window.length_s, o.t_since_start_s[i], o.horiz_m[i]);
    }
    for (std::size_t i = 0; i < v.one_step.window_start_s.size(); ++i)
      windows += fmt::format("{},{:.2f},{:.6f},{:.6f}\n", name, v.one_step.window_start_s[i],
                             v.one_step.window_rmse_ekf_m[i], v.one_step.window_rmse_dkf_m[i]);
    for (const auto& e : v.training.history.history)
      history += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.2f}\n", name, e.epoch, e.train_loss,
                             e.val_loss, e.learning_rate, e.elapsed_s);
    learn::SequenceModel<float> m = *v.training.model;
    m.metadata["training_data"] =
        fmt::format("{}, t < {:.1f} s (EKF posteriors)", dataset, r.t_split_s);
    std::filesystem::create_directories(dir / "models");
    write_model_file(dir / "models" / (name + ".dkfm"), m);
  }
  j["variants"] = vars;
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  write_file_atomic(dir / "outages.csv", outages);
  write_file_atomic(dir / "outage_curves.csv", curves);
  write_file_atomic(dir / "one_step_windows.csv", windows);
  write_file_atomic(dir / "training_history.csv", history);
  write_file_atomic(dir / "summary.md", deep_summary_text(r, dataset));
}

}  // namespace dkf::io
