#pragma once
// Supervised training of a motion model across drives: the network reads raw IMU windows, its head
// is scored against the reference's vehicle-frame velocity and stops (motion_head.hpp). Inputs are
// standardised with the training drives' statistics only; the validation drives choose the epoch
// (early stopping) and nothing else.
#include <cstdint>
#include <string>
#include <vector>

#include "learn/conv_net.hpp"
#include "motion/motion_data.hpp"
#include "motion/motion_model.hpp"

namespace dkf::motion {

/// Training-time perturbation of the raw IMU inputs, as AI-IMU trains (noise and bias augmentation;
/// Brossard, Barrau, Bonnabel 2020): per training sequence a constant bias per axis drawn from
/// N(0, bias^2), and white noise N(0, noise^2) per record. The validation data are never perturbed,
/// so early stopping still scores the drives as they are.
struct InputAugmentation {
  double gyro_bias_radps = 0.0, acc_bias_mps2 = 0.0;
  double gyro_noise_radps = 0.0, acc_noise_mps2 = 0.0;
  bool active() const {
    return gyro_bias_radps > 0.0 || acc_bias_mps2 > 0.0 || gyro_noise_radps > 0.0 ||
           acc_noise_mps2 > 0.0;
  }
};

/// splitmix64 (Steele, Lea, Flood 2014): portable, so a seed gives the same numbers everywhere,
/// which the standard library's distributions do not promise.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t operator()() {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

/// Standard normal draws from SplitMix64 by Box-Muller.
class PortableNormal {
 public:
  explicit PortableNormal(std::uint64_t seed) : bits_{seed} {}
  double operator()();

 private:
  SplitMix64 bits_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Adds the perturbation to B sequences of W records each, side by side in X (rows: gyro x, y, z in
/// rad/s, then accelerometer x, y, z in m/s^2, as motion_data.hpp builds them), in place.
void augment_inputs(Eigen::MatrixXf& X, int B, int W, const InputAugmentation& a,
                    PortableNormal& normal);

struct MotionTrainOptions {
  learn::ConvNetSpec net;   ///< input_channels and head_size are set by the trainer
  int chunk_outputs = 500;  ///< epochs scored per training sequence
  int batch = 16;           ///< sequences per step
  int epochs = 30;
  int patience = 6;  ///< stop after this many epochs without a better validation loss
  double learning_rate = 1e-3;
  double clip_norm = 5.0;
  std::uint64_t seed = 1;
  HeadSpec head;              ///< bounds; speed_mean/std are set from the training data
  InputAugmentation augment;  ///< off by default
};

struct MotionTrainReport {
  std::vector<double> train_loss, val_loss;  ///< per epoch, mean per scored record
  std::vector<LossParts> val_parts;          ///< per epoch: lateral, vertical, speed, stops
  int best_epoch = -1;                       ///< 0-based
  double best_val_loss = 0.0;
  std::size_t train_records = 0, val_records = 0;
  std::size_t parameters = 0;
  double seconds = 0.0;
};

/// vf: the vehicle frame the data's targets were built in, imu_rate_hz the data's rate (both
/// stored in the model). train must hold scored records; val may be empty (then the last epoch is
/// kept).
MotionModel train_motion_model(const std::vector<MotionData>& train,
                               const std::vector<MotionData>& val, const filter::VehicleFrame& vf,
                               double imu_rate_hz, const MotionTrainOptions& opt,
                               MotionTrainReport* report = nullptr);

/// Mean loss per scored record of a model on data (the validation metric).
double evaluate_motion_loss(MotionModel& model, const std::vector<MotionData>& data,
                            int chunk_outputs);

}  // namespace dkf::motion
