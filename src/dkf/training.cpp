#include "dkf/training.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <unordered_map>

#include "common/error.hpp"

namespace dkf::deep {

PosteriorSeries posterior_series(const std::vector<filter::EpochRecord>& records, double t_begin,
                                 double t_end, double max_step_s) {
  PosteriorSeries s;
  if (max_step_s <= 0.0) {
    std::vector<double> dts;
    double last = -1.0;
    for (const auto& r : records) {
      if (!r.gnss_due) continue;
      if (last >= 0.0) dts.push_back(r.t_s - last);
      last = r.t_s;
    }
    if (dts.empty()) return s;
    std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2),
                     dts.end());
    max_step_s = 1.5 * dts[dts.size() / 2];
  }
  for (const auto& r : records) {
    if (!r.gnss_used || r.t_s < t_begin || r.t_s >= t_end) continue;
    if (!s.epochs.empty() && r.t_s - s.epochs.back().t_s > max_step_s)
      s.breaks.push_back(s.epochs.size());
    s.epochs.push_back(r);
  }
  return s;
}

PosteriorSeries smoothed_series(const std::vector<filter::EpochRecord>& records,
                                const std::vector<filter::SmootherNode>& nodes, double t_begin,
                                double t_end, double max_step_s) {
  PosteriorSeries s = posterior_series(records, t_begin, t_end, max_step_s);
  std::size_t b = 0;
  while (b < nodes.size() && nodes[b].t_s < t_begin) ++b;
  std::size_t e = b;
  while (e < nodes.size() && nodes[e].t_s < t_end) ++e;
  const std::vector<filter::SmoothedError> sm = filter::smooth_closed_loop(nodes, b, e);
  std::unordered_map<std::size_t, std::size_t> at;  // record index -> smoothed GNSS event
  for (std::size_t k = b; k < e; ++k)
    if (nodes[k].gnss) at[nodes[k].record_index] = k - b;
  s.target_state.reserve(s.epochs.size());
  for (const auto& r : s.epochs) {
    const auto it = at.find(r.index);
    if (it == at.end())
      throw NumericalError("smoothed_series: no smoother event for the GNSS epoch at t = " +
                           std::to_string(r.t_s) + " s (was record_smoother_nodes on?)");
    s.target_state.push_back(sm[it->second].correction);
  }
  return s;
}

PosteriorSeries training_series(const std::vector<filter::EpochRecord>& records,
                                const std::vector<filter::SmootherNode>& nodes,
                                const FeatureOptions& f, double t_begin, double t_end) {
  return f.targets_from == TargetSource::kSmoother ? smoothed_series(records, nodes, t_begin, t_end)
                                                   : posterior_series(records, t_begin, t_end);
}

void append_series(PosteriorSeries& a, const PosteriorSeries& b) {
  const std::size_t off = a.epochs.size();
  if (off > 0 && !b.epochs.empty()) a.breaks.push_back(off);
  for (std::size_t br : b.breaks) a.breaks.push_back(off + br);
  // Targets: keep one list for all epochs as soon as either part has its own.
  if (!a.target_state.empty() || !b.target_state.empty()) {
    if (a.target_state.empty())
      for (std::size_t i = 0; i < off; ++i) a.target_state.push_back(a.epochs[i].dx_posterior);
    for (std::size_t i = 0; i < b.epochs.size(); ++i) a.target_state.push_back(b.target(i));
  }
  a.epochs.insert(a.epochs.end(), b.epochs.begin(), b.epochs.end());
}

WindowSet make_windows(const PosteriorSeries& s, const FeatureOptions& f, int T) {
  // Window starting at i: inputs at epochs i..i+T-1, targets for epochs i+1..i+T.
  std::vector<std::size_t> starts;
  std::size_t next_break = 0;
  for (std::size_t i = 0; i + static_cast<std::size_t>(T) < s.epochs.size(); ++i) {
    while (next_break < s.breaks.size() && s.breaks[next_break] <= i) ++next_break;
    if (next_break < s.breaks.size() && s.breaks[next_break] <= i + static_cast<std::size_t>(T))
      continue;
    starts.push_back(i);
  }
  WindowSet w;
  const auto N = static_cast<Eigen::Index>(starts.size());
  w.inputs.length = T;
  w.targets.length = T;
  w.inputs.data.resize(f.input_size(), N * T);
  w.targets.data.resize(f.output_size(), N * T);
  for (Eigen::Index n = 0; n < N; ++n) {
    const std::size_t i0 = starts[static_cast<std::size_t>(n)];
    for (int t = 0; t < T; ++t) {
      const std::size_t i = i0 + static_cast<std::size_t>(t);
      const auto& now = s.epochs[i];
      w.inputs.data.col(n * T + t) = input_vector(f, now.dx_posterior, now);
      // An increment target is relative to the input (the deployed model adds it to x+_now).
      w.targets.data.col(n * T + t) = target_vector(f, s.target(i + 1), now.dx_posterior);
    }
  }
  return w;
}

TrainOutcome train_model(const PosteriorSeries& train, const PosteriorSeries& val,
                         const FeatureOptions& f, const ModelOptions& m,
                         const std::function<void(const learn::EpochReport&)>& on_progress) {
  TrainHooks h;
  h.on_progress = on_progress;
  return train_model(train, val, f, m, h);
}

FeatureOptions features_from_metadata(const learn::SequenceModel<float>& model,
                                      int& sequence_length) {
  auto get = [&](const char* key) {
    const auto it = model.metadata.find(key);
    if (it == model.metadata.end())
      throw InputError(std::string("the model has no '") + key +
                       "' in its metadata: not trained by dkf train?");
    return it->second;
  };
  FeatureOptions f;
  const std::string in = get("dkf.inputs"), tg = get("dkf.target"), out = get("dkf.outputs");
  f.inputs = in == "errors" ? Inputs::kErrors : Inputs::kErrorsImuNav;
  f.target = tg == "absolute" ? Target::kAbsolute : Target::kIncrement;
  f.outputs = out == "pos3"      ? Outputs::kPos3
              : out == "posvel6" ? Outputs::kPosVel6
              : out == "nav9"    ? Outputs::kNav9
                                 : Outputs::kAll15;
  // Models written before the smoother existed were trained on the filter's x+.
  const auto tf = model.metadata.find("dkf.targets_from");
  f.targets_from = tf != model.metadata.end() && tf->second == "smoother" ? TargetSource::kSmoother
                                                                          : TargetSource::kFilter;
  sequence_length = std::stoi(get("sequence_length"));
  if (model.spec().input_size != f.input_size() || model.spec().output_size != f.output_size())
    throw InputError("the model's sizes do not match its metadata (inputs " + in + ", outputs " +
                     out + ")");
  return f;
}

TrainOutcome train_model(const PosteriorSeries& train, const PosteriorSeries& val,
                         const FeatureOptions& f, const ModelOptions& m, const TrainHooks& hooks) {
  const auto& on_progress = hooks.on_progress;
  const WindowSet tw = make_windows(train, f, m.sequence_length);
  const WindowSet vw = make_windows(val, f, m.sequence_length);
  if (tw.inputs.count() < 10)
    throw InputError("too few GNSS epochs to train the modelling step (" +
                     std::to_string(tw.inputs.count()) + " windows of " +
                     std::to_string(m.sequence_length) + ")");
  learn::ModelSpec spec;
  spec.cell = m.cell;
  spec.input_size = f.input_size();
  spec.hidden_sizes = m.hidden_sizes;
  spec.output_size = f.output_size();
  spec.loss = m.loss;
  spec.output_mode = learn::OutputMode::Sequence;
  TrainOutcome out;
  out.model = std::make_shared<learn::SequenceModel<float>>(spec, m.trainer.seed);
  learn::TrainerOptions topt = m.trainer;
  const bool have_val = vw.inputs.count() > 0;
  if (have_val) topt.validation_fraction = 0.0;
  if (hooks.resume_model) {
    if (hooks.resume_model->parameter_count() != out.model->parameter_count())
      throw InputError("the checkpoint's model does not match this variant's architecture");
    *out.model = *hooks.resume_model;
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  out.model->metadata["inputs"] = join(f.input_names());
  out.model->metadata["outputs"] = join(f.output_names());
  out.model->metadata["sequence_length"] = std::to_string(m.sequence_length);
  out.model->metadata["dkf.inputs"] = to_string(f.inputs);
  out.model->metadata["dkf.target"] = to_string(f.target);
  out.model->metadata["dkf.outputs"] = to_string(f.outputs);
  out.model->metadata["dkf.targets_from"] = to_string(f.targets_from);
  learn::Trainer<float> trainer(*out.model, topt);
  if (on_progress) trainer.on_progress = on_progress;
  if (hooks.on_epoch_end) trainer.on_epoch_end = hooks.on_epoch_end;
  if (hooks.resume_state) trainer.resume(*hooks.resume_state);
  const auto t0 = std::chrono::steady_clock::now();
  out.history = have_val ? trainer.fit(tw.inputs, tw.targets, &vw.inputs, &vw.targets)
                         : trainer.fit(tw.inputs, tw.targets);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.train_windows = static_cast<std::size_t>(tw.inputs.count());
  out.val_windows = static_cast<std::size_t>(vw.inputs.count());
  return out;
}

}  // namespace dkf::deep
