#include "motion/motion_training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "common/error.hpp"
#include "learn/optimizer.hpp"

namespace dkf::motion {

namespace {

/// One training sequence: inputs [start, start + W) of a segment, scored at the last
/// chunk_outputs positions.
struct Chunk {
  const MotionSegment* seg;
  Eigen::Index start;
};

std::vector<Chunk> make_chunks(const std::vector<MotionData>& data, int W, int outputs) {
  std::vector<Chunk> out;
  for (const auto& d : data)
    for (const auto& s : d.segments)
      for (Eigen::Index st = 0; st + W <= s.X.cols(); st += outputs) out.push_back({&s, st});
  return out;
}

/// Loss (summed) and scored count of one batch; fills dY when given.
double batch_loss(const HeadSpec& head, const Eigen::MatrixXf& Y, const std::vector<Chunk>& chunks,
                  std::size_t first, int B, int W, int L, int rf, Eigen::MatrixXf* dY,
                  std::size_t& scored, LossParts* parts = nullptr) {
  double sum = 0.0;
  for (int b = 0; b < B; ++b) {
    const Chunk& c = chunks[first + static_cast<std::size_t>(b)];
    for (int j = 0; j < L; ++j) {
      const Eigen::Index col = static_cast<Eigen::Index>(b) * L + j;
      const std::size_t rec = static_cast<std::size_t>(c.start + j + rf - 1);
      if (!c.seg->valid[rec]) {
        if (dY) dY->col(col).setZero();
        continue;
      }
      Head z, dz;
      LossParts p;
      for (int k = 0; k < kHeadSize; ++k) z[static_cast<std::size_t>(k)] = Y(k, col);
      sum += head_loss(head, z, c.seg->y[rec], dz, &p);
      if (parts)
        for (std::size_t k = 0; k < p.size(); ++k) (*parts)[k] += p[k];
      ++scored;
      if (dY)
        for (int k = 0; k < kHeadSize; ++k)
          (*dY)(k, col) = static_cast<float>(dz[static_cast<std::size_t>(k)]);
    }
  }
  (void)W;
  return sum;
}

/// augment: the training batches' perturbation (null for validation), applied to the raw inputs.
void fill_batch(const std::vector<Chunk>& chunks, std::size_t first, int B, int W,
                const learn::Normalizer<float>& norm, Eigen::MatrixXf& X,
                const InputAugmentation* augment = nullptr, PortableNormal* normal = nullptr) {
  X.resize(kChannels, static_cast<Eigen::Index>(B) * W);
  for (int b = 0; b < B; ++b) {
    const Chunk& c = chunks[first + static_cast<std::size_t>(b)];
    X.middleCols(static_cast<Eigen::Index>(b) * W, W) = c.seg->X.middleCols(c.start, W);
  }
  if (augment && augment->active()) augment_inputs(X, B, W, *augment, *normal);
  norm.normalize(X);
}

double mean_loss(learn::ConvNet<float>& net, const HeadSpec& head, const std::vector<Chunk>& chunks,
                 int W, int L, int B, LossParts* parts = nullptr) {
  const int rf = net.spec().receptive_field();
  double sum = 0.0;
  std::size_t scored = 0;
  Eigen::MatrixXf X;
  for (std::size_t i = 0; i < chunks.size(); i += static_cast<std::size_t>(B)) {
    const int b = static_cast<int>(std::min<std::size_t>(B, chunks.size() - i));
    fill_batch(chunks, i, b, W, net.input_normalizer, X);
    const Eigen::MatrixXf& Y = net.forward(X, W, b, false);
    sum += batch_loss(head, Y, chunks, i, b, W, L, rf, nullptr, scored, parts);
  }
  if (parts && scored)
    for (double& p : *parts) p /= static_cast<double>(scored);
  return scored ? sum / static_cast<double>(scored) : 0.0;
}

}  // namespace

double evaluate_motion_loss(MotionModel& model, const std::vector<MotionData>& data,
                            int chunk_outputs) {
  const int rf = model.net.spec().receptive_field();
  const int W = chunk_outputs + rf - 1;
  return mean_loss(model.net, model.head, make_chunks(data, W, chunk_outputs), W, chunk_outputs,
                   16);
}

MotionModel train_motion_model(const std::vector<MotionData>& train,
                               const std::vector<MotionData>& val, const filter::VehicleFrame& vf,
                               double imu_rate_hz, const MotionTrainOptions& opt,
                               MotionTrainReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  learn::ConvNetSpec spec = opt.net;
  spec.input_channels = kChannels;
  spec.head_size = kHeadSize;
  spec.validate();
  MotionModel mm{
      learn::ConvNet<float>(spec, opt.seed), opt.head, vf.C_bv, vf.lever_b_m, imu_rate_hz, {}, {}};
  const int rf = spec.receptive_field();
  const int L = opt.chunk_outputs, W = L + rf - 1, B = opt.batch;
  const std::vector<Chunk> tr = make_chunks(train, W, L), va = make_chunks(val, W, L);
  if (tr.empty())
    throw InputError("motion training: no training drive has a stretch without gaps of " +
                     std::to_string(W) + " records");

  // Input statistics and the forward-speed scale from the training drives only.
  std::size_t n = 0;
  for (const auto& d : train) n += d.records();
  Eigen::MatrixXf all(kChannels, static_cast<Eigen::Index>(n));
  Eigen::Index col = 0;
  double s1 = 0.0, s2 = 0.0;
  std::size_t nv = 0;
  for (const auto& d : train)
    for (const auto& s : d.segments) {
      all.middleCols(col, s.X.cols()) = s.X;
      col += s.X.cols();
      for (std::size_t i = 0; i < s.y.size(); ++i)
        if (s.valid[i]) {
          s1 += s.y[i].v_fwd_mps;
          s2 += s.y[i].v_fwd_mps * s.y[i].v_fwd_mps;
          ++nv;
        }
    }
  mm.net.input_normalizer.fit(all);
  mm.head.speed_mean_mps = s1 / static_cast<double>(std::max<std::size_t>(nv, 1));
  mm.head.speed_std_mps =
      std::sqrt(std::max(1e-6, s2 / static_cast<double>(std::max<std::size_t>(nv, 1)) -
                                   mm.head.speed_mean_mps * mm.head.speed_mean_mps));

  learn::OptimizerOptions oo;
  oo.type = learn::OptimizerType::Adam;
  oo.learning_rate = opt.learning_rate;
  oo.lr_decay = 0.0;
  learn::Optimizer<float> adam(oo, mm.net.parameter_count());

  MotionTrainReport rep;
  rep.train_records = nv;
  rep.parameters = static_cast<std::size_t>(mm.net.parameter_count());
  learn::Vec<float> best = mm.net.parameters();
  double best_val = std::numeric_limits<double>::infinity();
  int since_best = 0;
  std::vector<std::size_t> order(tr.size());
  std::iota(order.begin(), order.end(), 0);
  SplitMix64 next{opt.seed * 0x9E3779B97F4A7C15ull + 1};    // the shuffling order
  PortableNormal normal(opt.seed ^ 0xA24BAED4963EE407ull);  // the augmentation's own stream
  Eigen::MatrixXf X, dY;
  std::vector<Chunk> shuffled(tr.size(), tr.front());
  for (int epoch = 0; epoch < opt.epochs; ++epoch) {
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[next() % i]);
    for (std::size_t i = 0; i < order.size(); ++i) shuffled[i] = tr[order[i]];
    double sum = 0.0;
    std::size_t scored = 0;
    for (std::size_t i = 0; i < shuffled.size(); i += static_cast<std::size_t>(B)) {
      const int b = static_cast<int>(std::min<std::size_t>(B, shuffled.size() - i));
      fill_batch(shuffled, i, b, W, mm.net.input_normalizer, X, &opt.augment, &normal);
      const Eigen::MatrixXf& Y = mm.net.forward(X, W, b, true);
      dY.resize(kHeadSize, Y.cols());
      std::size_t sc = 0;
      sum += batch_loss(mm.head, Y, shuffled, i, b, W, L, rf, &dY, sc);
      if (sc == 0) continue;
      scored += sc;
      dY /= static_cast<float>(sc);  // the mean over the batch's scored records
      mm.net.zero_grad();
      mm.net.backward(dY);
      learn::clip_grad_norm(mm.net.gradients(), opt.clip_norm);
      adam.step(mm.net.parameters(), mm.net.gradients());
    }
    rep.train_loss.push_back(scored ? sum / static_cast<double>(scored) : 0.0);
    LossParts parts{};
    const double v =
        va.empty() ? rep.train_loss.back() : mean_loss(mm.net, mm.head, va, W, L, B, &parts);
    rep.val_loss.push_back(v);
    rep.val_parts.push_back(parts);
    if (v < best_val) {
      best_val = v;
      best = mm.net.parameters();
      rep.best_epoch = epoch;
      since_best = 0;
    } else if (++since_best >= opt.patience) {
      break;
    }
  }
  mm.net.parameters() = best;
  rep.best_val_loss = best_val;
  for (const auto& d : val) rep.val_records += d.valid_records();
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mm.store_metadata();
  if (report) *report = rep;
  return mm;
}

double PortableNormal::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Two uniforms in (0, 1] from the top 53 bits; Box-Muller gives two independent normals.
  const double u1 = (static_cast<double>(bits_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(bits_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  constexpr double kTwoPi = 6.283185307179586;
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

void augment_inputs(Eigen::MatrixXf& X, int B, int W, const InputAugmentation& a,
                    PortableNormal& normal) {
  const double bias[kChannels] = {a.gyro_bias_radps, a.gyro_bias_radps, a.gyro_bias_radps,
                                  a.acc_bias_mps2,   a.acc_bias_mps2,   a.acc_bias_mps2};
  const double noise[kChannels] = {a.gyro_noise_radps, a.gyro_noise_radps, a.gyro_noise_radps,
                                   a.acc_noise_mps2,   a.acc_noise_mps2,   a.acc_noise_mps2};
  for (int b = 0; b < B; ++b) {
    const Eigen::Index c0 = static_cast<Eigen::Index>(b) * W;
    for (int ch = 0; ch < kChannels; ++ch) {
      const float offset = static_cast<float>(bias[ch] * normal());
      for (Eigen::Index k = 0; k < W; ++k)
        X(ch, c0 + k) += offset + static_cast<float>(noise[ch] > 0.0 ? noise[ch] * normal() : 0.0);
    }
  }
}

}  // namespace dkf::motion
