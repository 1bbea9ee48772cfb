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

struct MotionTrainOptions {
  learn::ConvNetSpec net;   ///< input_channels and head_size are set by the trainer
  int chunk_outputs = 500;  ///< epochs scored per training sequence
  int batch = 16;           ///< sequences per step
  int epochs = 30;
  int patience = 6;  ///< stop after this many epochs without a better validation loss
  double learning_rate = 1e-3;
  double clip_norm = 5.0;
  std::uint64_t seed = 1;
  HeadSpec head;  ///< bounds; speed_mean/std are set from the training data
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
