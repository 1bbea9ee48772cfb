#pragma once
// The learned modelling step (the paper's Eqs. 18-21) as a filter::ModellingStep: it keeps the
// inputs of the last T GNSS epochs, and predicts x+-_{t} by running the network over that window
// (the paper's predictive network of Figure 4, used as it was trained: T steps from a zero latent
// state). While it bridges an outage its own predictions take the place of the posteriors in the
// window.
#include <deque>
#include <memory>

#include "dkf/features.hpp"
#include "filter/modelling_step.hpp"
#include "learn/sequence_model.hpp"

namespace dkf::deep {

class LearnedStep : public filter::ModellingStep {
 public:
  LearnedStep(std::shared_ptr<const learn::SequenceModel<float>> model,
              const FeatureOptions& features, int sequence_length);

  void observe(const filter::EpochRecord& rec) override;
  std::optional<filter::ModelPrediction> predict(const filter::EpochRecord& rec) override;
  std::unique_ptr<filter::ModellingStep> clone() const override;

 private:
  void push(const Eigen::VectorXf& u);
  std::optional<Eigen::VectorXf> run_window();

  std::shared_ptr<const learn::SequenceModel<float>> model_;
  std::shared_ptr<learn::SequenceModel<float>> work_;  // forward() needs a mutable workspace
  FeatureOptions features_;
  int T_;
  std::deque<Eigen::VectorXf> window_;
  filter::Vec15 last_x_ = filter::Vec15::Zero();  ///< the latest x+ (observed or predicted)
  std::size_t predicted_epoch_ = static_cast<std::size_t>(-1);  ///< epoch of the last prediction
};

}  // namespace dkf::deep
