#include "learn/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "common/error.hpp"
#include "learn/data_parallel.hpp"

namespace dkf::learn {

namespace {
// Fisher-Yates with our own bounded draw: std::shuffle's algorithm is unspecified, so it would
// give different batches with different standard libraries.
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
void shuffle(std::vector<Eigen::Index>& v, std::uint64_t seed) {
  std::uint64_t s = seed;
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = std::size_t(splitmix64(s) % i);
    std::swap(v[i - 1], v[j]);
  }
}

template <class S>
SequenceSet<S> subset(const SequenceSet<S>& s, const std::vector<Eigen::Index>& idx,
                      std::size_t from, std::size_t to) {
  SequenceSet<S> o;
  o.length = s.length;
  o.data.resize(s.data.rows(), Eigen::Index(to - from) * s.length);
  for (std::size_t k = from; k < to; ++k)
    o.data.middleCols(Eigen::Index(k - from) * s.length, s.length) =
        s.data.middleCols(idx[k] * s.length, s.length);
  return o;
}
}  // namespace

template <class S>
Trainer<S>::Trainer(SequenceModel<S>& model, const TrainerOptions& options)
    : model_(model), opt_(options) {}

template <class S>
void Trainer<S>::gather(const SequenceSet<S>& set, const std::vector<Eigen::Index>& idx,
                        std::size_t first, int B, int t0, int len, Mat<S>& out) const {
  out.resize(set.features(), Eigen::Index(len) * B);
  for (int b = 0; b < B; ++b) {
    const Eigen::Index base = idx[first + b] * set.length + t0;
    for (int t = 0; t < len; ++t) out.col(Eigen::Index(t) * B + b) = set.data.col(base + t);
  }
}

template <class S>
double Trainer<S>::evaluate(const SequenceSet<S>& in, const SequenceSet<S>& tg) {
  const Eigen::Index n = in.count();
  std::vector<Eigen::Index> idx(n);
  for (Eigen::Index i = 0; i < n; ++i) idx[i] = i;
  const int T = in.length;
  Mat<S> x, y;
  double sum = 0;
  for (Eigen::Index first = 0; first < n; first += opt_.batch_size) {
    const int B = int(std::min<Eigen::Index>(opt_.batch_size, n - first));
    gather(in, idx, first, B, 0, T, x);
    gather(tg, idx, first, B, 0, tg.length, y);
    model_.forward(x, T, B);
    sum += double(model_.loss(y)) * B;
  }
  return n > 0 ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

template <class S>
TrainResult Trainer<S>::fit(const SequenceSet<S>& inputs, const SequenceSet<S>& targets,
                            const SequenceSet<S>* val_in, const SequenceSet<S>* val_tg) {
  const auto& spec = model_.spec();
  const bool last = spec.output_mode == OutputMode::LastStep;
  auto check = [&](const SequenceSet<S>& in, const SequenceSet<S>& tg, const char* what) {
    const std::string w = std::string("training: ") + what;
    if (in.length < 1 || in.data.cols() % in.length != 0)
      throw InputError(w + " inputs: column count is not a multiple of the sequence length");
    if (in.features() != spec.input_size)
      throw InputError(w + " inputs have " + std::to_string(in.features()) +
                       " features, the model takes " + std::to_string(spec.input_size));
    if (tg.features() != spec.output_size)
      throw InputError(w + " targets have " + std::to_string(tg.features()) +
                       " features, the model gives " + std::to_string(spec.output_size));
    if (tg.length != (last ? 1 : in.length) || tg.count() != in.count())
      throw InputError(w + " targets do not match the inputs in count or length");
  };
  check(inputs, targets, "");
  if ((val_in == nullptr) != (val_tg == nullptr))
    throw InputError("training: validation inputs and targets must be given together");
  if (val_in) check(*val_in, *val_tg, "validation");
  if (opt_.batch_size < 1) throw InputError("training: batch size must be positive");

  // Threads for this run only: the caller's setting comes back afterwards.
  struct ThreadsGuard {
    int previous = num_threads();
    ~ThreadsGuard() { set_num_threads(previous); }
  } threads_guard;
  set_num_threads(opt_.threads);
  const std::uint64_t seed = opt_.seed;

  // Split, then normalize with statistics of the training split only.
  std::vector<Eigen::Index> all(inputs.count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = Eigen::Index(i);
  SequenceSet<S> tr_in, tr_tg, va_in, va_tg;
  if (val_in) {
    tr_in = inputs, tr_tg = targets, va_in = *val_in, va_tg = *val_tg;
  } else {
    shuffle(all, seed ^ 0x5eedULL);
    const std::size_t nv = std::size_t(std::floor(opt_.validation_fraction * double(all.size())));
    const std::size_t nt = all.size() - nv;
    if (nt == 0) throw InputError("training: no sequences left for training after the split");
    tr_in = subset(inputs, all, 0, nt), tr_tg = subset(targets, all, 0, nt);
    va_in = subset(inputs, all, nt, all.size()), va_tg = subset(targets, all, nt, all.size());
  }
  if (opt_.normalize) {
    model_.input_normalizer.fit(tr_in.data);
    model_.output_normalizer.fit(tr_tg.data);
  }
  for (auto* s : {&tr_in, &va_in}) model_.input_normalizer.normalize(s->data);
  for (auto* s : {&tr_tg, &va_tg}) model_.output_normalizer.normalize(s->data);
  const bool has_val = va_in.count() > 0;

  Optimizer<S> optim(opt_.optimizer, model_.parameter_count());
  if (resumed_) {
    optim.steps = state_.optimizer_steps;
    if (state_.optimizer_m.size() == optim.m.size()) optim.m = state_.optimizer_m;
    if (state_.optimizer_v.size() == optim.v.size()) optim.v = state_.optimizer_v;
  } else {
    state_ = TrainerState<S>{};
  }

  const int T = tr_in.length;
  const int chunk = opt_.tbptt_length > 0 && opt_.tbptt_length < T ? opt_.tbptt_length : T;
  const Eigen::Index n = tr_in.count();
  std::vector<Eigen::Index> order(n);
  Mat<S> x, y;
  RecurrentState<S> carry;
  TrainResult result;
  std::optional<DataParallel<S>> parallel;
  if (opt_.threads > 1) parallel.emplace(model_, opt_.threads);
  const auto t_start = std::chrono::steady_clock::now();
  const int first_epoch = state_.next_epoch;

  for (int epoch = first_epoch; epoch < opt_.epochs; ++epoch) {
    for (Eigen::Index i = 0; i < n; ++i) order[i] = i;
    // A seed per epoch, so that a resumed run shuffles exactly as the uninterrupted one.
    std::uint64_t es = seed + 0x1000193ULL * std::uint64_t(epoch + 1);
    shuffle(order, splitmix64(es));
    double loss_sum = 0;
    for (Eigen::Index first = 0; first < n; first += opt_.batch_size) {
      const int B = int(std::min<Eigen::Index>(opt_.batch_size, n - first));
      for (int t0 = 0; t0 < T; t0 += chunk) {
        const int len = std::min(chunk, T - t0);
        const bool final_chunk = t0 + len == T;
        gather(tr_in, order, first, B, t0, len, x);
        const bool par = parallel && B >= parallel->shards();
        // Each chunk starts from the state the previous one ended in, as a constant.
        if (par) {
          parallel->forward(x, len, B, t0 > 0);
        } else {
          if (t0 > 0) carry = model_.final_state();
          model_.forward(x, len, B, t0 > 0 ? &carry : nullptr);
        }
        if (last && !final_chunk) continue;  // the only target is at the end
        if (last)
          gather(tr_tg, order, first, B, 0, 1, y);
        else
          gather(tr_tg, order, first, B, t0, len, y);
        model_.zero_grad();
        const double L = double(par ? parallel->backward(y) : model_.backward(y));
        loss_sum += L * B * (last ? T : len);
        clip_grad_norm(model_.gradients(), opt_.clip_norm);
        optim.step(model_.parameters(), model_.gradients());
      }
    }
    EpochReport rep;
    rep.epoch = epoch;
    rep.epochs = opt_.epochs;
    rep.train_loss = loss_sum / (double(n) * T);
    rep.learning_rate = optim.current_learning_rate();
    if (!std::isfinite(rep.train_loss))
      throw NumericalError("training: the loss is not finite at epoch " + std::to_string(epoch));
    if (has_val) rep.val_loss = evaluate(va_in, va_tg);
    rep.best = !has_val || rep.val_loss < state_.best_val_loss;
    if (rep.best) {
      state_.best_val_loss = has_val ? rep.val_loss : rep.train_loss;
      state_.best_epoch = epoch;
      state_.epochs_since_best = 0;
      if (has_val) state_.best_parameters = model_.parameters();
    } else {
      ++state_.epochs_since_best;
    }
    state_.next_epoch = epoch + 1;
    state_.optimizer_steps = optim.steps;
    state_.optimizer_m = optim.m;
    state_.optimizer_v = optim.v;
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    rep.elapsed_s = el;
    rep.remaining_s = el / double(epoch + 1 - first_epoch) * double(opt_.epochs - epoch - 1);
    result.history.push_back(rep);
    if (on_progress) on_progress(rep);
    if (on_epoch_end) on_epoch_end(rep, model_, state_);
    if (has_val && opt_.patience > 0 && state_.epochs_since_best >= opt_.patience) {
      result.stopped_early = true;
      break;
    }
  }
  if (has_val && state_.best_parameters.size() == model_.parameter_count())
    model_.parameters() = state_.best_parameters;
  result.best_epoch = state_.best_epoch;
  result.best_val_loss = state_.best_val_loss;
  resumed_ = false;
  return result;
}

std::string progress_line(const EpochReport& r) {
  char buf[200];
  const double left = r.remaining_s;
  std::snprintf(buf, sizeof buf,
                "epoch %d/%d  loss %.6g  val %s%s  lr %.4g  %.1f s, %.0f:%02.0f left", r.epoch + 1,
                r.epochs, r.train_loss,
                std::isnan(r.val_loss) ? "-" : std::to_string(r.val_loss).c_str(),
                r.best && !std::isnan(r.val_loss) ? " *" : "", r.learning_rate, r.elapsed_s,
                std::floor(left / 60), std::fmod(std::floor(left), 60.0));
  return buf;
}

template class Trainer<float>;
template class Trainer<double>;

}  // namespace dkf::learn
