// The motion network learns: on the simulated city drive, the reference's lateral velocity is given
// a slip whose spread grows with the true yaw rate (sigma = a + b |omega_z|, a known signal the IMU
// carries in its z gyro), and motion::train_motion_model must find it. Trained on the first part of
// the drive, scored on the rest (other turns, other IMU noise, other slip draws), against two
// independent references computed here: the best constant predictor of the training part (every
// head output fixed at its training value: the lateral sigma at the RMS slip) and the oracle that
// knows each record's true sigma (the floor of the lateral loss).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "../sim/modelled_error_drive.hpp"
#include "motion/motion_data.hpp"
#include "motion/motion_training.hpp"
#include "sim/rng.hpp"
#include "sim/simulate.hpp"

using namespace dkf;
using namespace dkf::motion;

namespace {

// The slip's spread: 5 cm/s on the straights, 1 m/s more per rad/s of yaw rate (the drive's
// corners turn at 0.3-0.6 rad/s: 0.35-0.65 m/s). Strong enough that knowing each record's sigma
// is worth about 0.66 nats per record over the constant, some 30 standard errors on the
// validation part (a slope of 0.25 gave 0.10 nats, about 10 standard errors: too little to tell).
constexpr double kSlipFloorMps = 0.05;
constexpr double kSlipPerYawRate = 1.0;  // m/s per rad/s
constexpr double kTrainFraction = 0.6;   // of the drive's records, from its start

double slip_sigma_mps(double yaw_rate_radps) {
  return kSlipFloorMps + kSlipPerYawRate * std::abs(yaw_rate_radps);
}

struct SlipDrive {
  MotionData train, val;
  std::vector<double> val_sigma_mps;  ///< true slip sigma at each validation record
};

/// The drive's records split in time; each target's lateral velocity replaced by the slip draw.
SlipDrive slip_drive() {
  sim::SimConfig cfg = dkf::test::modelled_error_drive(0.0);
  cfg.seed = 21;
  const sim::TruthRun truth = sim::simulate_truth(cfg);
  const sim::SimResult sr = sim::simulate(cfg, truth);
  MotionData all = build_motion_data(sr.data, sr.data.imu, filter::VehicleFrame{}, {});
  EXPECT_EQ(all.segments.size(), 1u);
  MotionSegment& seg = all.segments.front();
  EXPECT_EQ(seg.y.size(), truth.rates.size());
  sim::Rng rng(cfg.seed, 4242);
  std::vector<double> sigma(seg.y.size());
  for (std::size_t i = 0; i < seg.y.size(); ++i) {
    sigma[i] = slip_sigma_mps(truth.rates[i].gyro_b.z());
    seg.y[i].v_lat_mps = sigma[i] * rng.normal();
  }
  const auto split = static_cast<Eigen::Index>(kTrainFraction * double(seg.y.size()));
  auto part = [&](Eigen::Index from, Eigen::Index to, const char* name) {
    MotionData d;
    d.name = name;
    d.median_dt_s = all.median_dt_s;
    MotionSegment s;
    s.X = seg.X.middleCols(from, to - from);
    s.y.assign(seg.y.begin() + from, seg.y.begin() + to);
    s.valid.assign(seg.valid.begin() + from, seg.valid.begin() + to);
    d.segments.push_back(std::move(s));
    return d;
  };
  SlipDrive out;
  const auto n = static_cast<Eigen::Index>(seg.y.size());
  out.train = part(0, split, "train");
  out.val = part(split, n, "val");
  out.val_sigma_mps.assign(sigma.begin() + split, sigma.end());
  return out;
}

/// The raw head output that decodes to sigma within the head's bounds (inverse of the sigmoid).
double raw_log_sigma(double sigma, double lo, double hi) {
  const double s =
      (std::log(std::clamp(sigma, lo, hi)) - std::log(lo)) / (std::log(hi) - std::log(lo));
  const double p = std::clamp(s, 1e-9, 1.0 - 1e-9);
  return std::log(p / (1.0 - p));
}

/// Mean loss parts on data of one head held fixed.
LossParts constant_head_loss(const HeadSpec& spec, const Head& z, const MotionData& data,
                             int skip) {
  LossParts sum{};
  std::size_t n = 0;
  for (const auto& s : data.segments)
    for (std::size_t i = static_cast<std::size_t>(skip); i < s.y.size(); ++i) {
      if (!s.valid[i]) continue;
      Head dz;
      LossParts p;
      head_loss(spec, z, s.y[i], dz, &p);
      for (std::size_t k = 0; k < p.size(); ++k) sum[k] += p[k];
      ++n;
    }
  for (double& v : sum) v /= static_cast<double>(n);
  return sum;
}

double sum_of(const LossParts& p) {
  return p[0] + p[1] + p[2] + p[3];
}

}  // namespace

TEST(MotionLearning, TheNetworkLearnsASlipThatGrowsWithTheYawRate) {
  const SlipDrive drive = slip_drive();

  MotionTrainOptions opt;
  opt.chunk_outputs = 40;  // at 20 Hz: 2 s scored per sequence, enough sequences for 8-wide batches
  opt.batch = 8;
  opt.epochs = 40;
  opt.patience = 8;
  opt.learning_rate = 3e-3;
  opt.seed = 5;
  MotionTrainReport rep;
  MotionModel model =
      train_motion_model({drive.train}, {drive.val}, filter::VehicleFrame{}, 20.0, opt, &rep);
  const int rf = model.net.receptive_field();

  // The best constant head of the training part: the maximum-likelihood constants of each part
  // (RMS lateral and vertical velocity, mean and spread of the speed, the share of stops).
  double lat2 = 0, up2 = 0, fwd = 0, fwd2 = 0, stops = 0;
  std::size_t n = 0;
  for (const auto& s : drive.train.segments)
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      if (!s.valid[i]) continue;
      const HeadTarget& t = s.y[i];
      lat2 += t.v_lat_mps * t.v_lat_mps, up2 += t.v_up_mps * t.v_up_mps;
      fwd += t.v_fwd_mps, fwd2 += t.v_fwd_mps * t.v_fwd_mps, stops += t.stationary;
      ++n;
    }
  const double N = static_cast<double>(n), mean_fwd = fwd / N;
  const HeadSpec& hs = model.head;
  const double p_stop = std::clamp(stops / N, 1e-6, 1.0 - 1e-6);
  const Head z_const = {
      raw_log_sigma(std::sqrt(lat2 / N), hs.sigma_lat_min_mps, hs.sigma_lat_max_mps),
      raw_log_sigma(std::sqrt(up2 / N), hs.sigma_lat_min_mps, hs.sigma_lat_max_mps),
      (mean_fwd - hs.speed_mean_mps) / hs.speed_std_mps,
      raw_log_sigma(std::sqrt(std::max(0.0, fwd2 / N - mean_fwd * mean_fwd)), hs.sigma_fwd_min_mps,
                    hs.sigma_fwd_max_mps),
      std::log(p_stop / (1.0 - p_stop))};
  // Scored on the records the network is scored on: from the end of its first window on.
  const LossParts constant = constant_head_loss(hs, z_const, drive.val, rf - 1);

  // The network on the validation part, record by record, against the true sigma.
  const MotionSegment& vs = drive.val.segments.front();
  Eigen::MatrixXf X = vs.X;
  model.net.input_normalizer.normalize(X);
  const int W = static_cast<int>(X.cols());
  const Eigen::MatrixXf Y = model.net.forward(X, W, 1, false);
  // The constant head's lateral sigma, for the per-record gain of knowing the truth's.
  const double log_sigma_const = std::log(decode(hs, z_const).sigma_lat_mps);
  double oracle_lat = 0, gain_sum = 0, gain_sq = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  std::vector<double> ratio;
  std::size_t m = 0;
  for (int j = 0; j < model.net.output_length(W); ++j) {
    const auto rec = static_cast<std::size_t>(j + rf - 1);
    if (!vs.valid[rec]) continue;
    Head z;
    for (int k = 0; k < kHeadSize; ++k) z[static_cast<std::size_t>(k)] = Y(k, j);
    const double learned = std::log(decode(hs, z).sigma_lat_mps);
    const double truth = std::log(drive.val_sigma_mps[rec]);
    const double v = vs.y[rec].v_lat_mps;
    const double oracle = truth + 0.5 * v * v * std::exp(-2.0 * truth);
    const double g = log_sigma_const + 0.5 * v * v * std::exp(-2.0 * log_sigma_const) - oracle;
    oracle_lat += oracle, gain_sum += g, gain_sq += g * g;
    sx += truth, sy += learned, sxx += truth * truth, syy += learned * learned;
    sxy += truth * learned;
    ratio.push_back(std::exp(learned - truth));
    ++m;
  }
  const double M = static_cast<double>(m);
  oracle_lat /= M;
  // Standard error of the mean gain, the records taken as independent (the slip draws are; the
  // sigmas they are drawn with vary slowly, so this is a lower bound).
  const double gain_se =
      std::sqrt(std::max(0.0, gain_sq / M - (gain_sum / M) * (gain_sum / M)) / M);
  const double corr = (sxy / M - sx / M * sy / M) /
                      std::sqrt((sxx / M - sx / M * sx / M) * (syy / M - sy / M * sy / M));
  std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
  const double median_ratio = ratio[ratio.size() / 2];

  const LossParts learned = rep.val_parts[static_cast<std::size_t>(rep.best_epoch)];
  std::printf(
      "validation (%zu records): loss %.4f, constant predictor %.4f; lateral part: network %.4f, "
      "constant %.4f, oracle %.4f (gain %.4f +- %.4f); log sigma_lat vs truth: correlation "
      "%.3f, median ratio %.3f; best epoch %d of %zu, %.1f s\n",
      rep.val_records, rep.best_val_loss, sum_of(constant), learned[0], constant[0], oracle_lat,
      constant[0] - oracle_lat, gain_se, corr, median_ratio, rep.best_epoch + 1,
      rep.val_loss.size(), rep.seconds);

  // Bounds from the signal: knowing each record's sigma is worth constant - oracle nats per
  // record on the lateral part; the network must win at least half of that, and beat the
  // constant head on the whole loss. Its sigma is a function of |omega_z| as the truth's is, so
  // their logs must go together (correlation 0.9) and be of the same size (median within 20 %).
  const double gain = constant[0] - oracle_lat;
  // The signal is there to be learned: half the gain is at least 5 standard errors clear of 0.
  ASSERT_GT(gain, 10.0 * gain_se);
  EXPECT_LT(learned[0], constant[0] - 0.5 * gain);
  EXPECT_LT(rep.best_val_loss, sum_of(constant));
  EXPECT_GT(corr, 0.9);
  EXPECT_GT(median_ratio, 0.8);
  EXPECT_LT(median_ratio, 1.25);
}
