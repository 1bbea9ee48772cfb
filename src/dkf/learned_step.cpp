#include "dkf/learned_step.hpp"

namespace dkf::deep {

LearnedStep::LearnedStep(std::shared_ptr<const learn::SequenceModel<float>> model,
                         const FeatureOptions& features, int sequence_length)
    : model_(std::move(model)),
      work_(std::make_shared<learn::SequenceModel<float>>(*model_)),
      features_(features),
      T_(sequence_length) {}

void LearnedStep::push(const Eigen::VectorXf& u) {
  window_.push_back(u);
  while (static_cast<int>(window_.size()) > T_) window_.pop_front();
}

void LearnedStep::observe(const filter::EpochRecord& rec) {
  last_x_ = rec.dx_posterior;
  // With the model's prior also used under GNSS (EM), the posterior of this epoch replaces the
  // prediction.
  if (predicted_epoch_ == rec.index && !window_.empty()) window_.pop_back();
  push(input_vector(features_, last_x_, rec));
}

std::optional<Eigen::VectorXf> LearnedStep::run_window() {
  if (static_cast<int>(window_.size()) < T_) return std::nullopt;
  learn::Mat<float> X(features_.input_size(), T_);
  for (int t = 0; t < T_; ++t) X.col(t) = window_[static_cast<std::size_t>(t)];
  const learn::Mat<float> Y = work_->predict(X, T_, 1);
  return Eigen::VectorXf(Y.col(Y.cols() - 1));
}

std::optional<filter::ModelPrediction> LearnedStep::predict(const filter::EpochRecord& rec) {
  const auto y = run_window();
  if (!y) return std::nullopt;
  const int n = features_.output_size();
  filter::ModelPrediction p;
  p.dx = to_error_state(features_, y->head(n), last_x_);
  if (model_->spec().loss == learn::LossType::GaussianNll) {
    // The predicted standard deviations follow the means (learn::SequenceModel::predict).
    p.variance.head(n) = y->segment(n, n).cast<double>().cwiseAbs2();
  }
  // The prediction stands in for the posterior from here on (closed loop while bridging).
  last_x_ = p.dx;
  predicted_epoch_ = rec.index;
  push(input_vector(features_, last_x_, rec));
  return p;
}

std::unique_ptr<filter::ModellingStep> LearnedStep::clone() const {
  auto c = std::make_unique<LearnedStep>(*this);
  c->work_ = std::make_shared<learn::SequenceModel<float>>(*model_);
  return c;
}

}  // namespace dkf::deep
