// Optimizer: RMSpropTFLike and Adam, element-wise over the packed parameters.
#include "common/nn/optimizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dronerl {

Optimizer::Optimizer(const OptimizerOptions& options, size_t param_count) : options_(options) {
  if (options.kind == "rmsprop") {
    second_.assign(param_count, 1.0f);  // TensorFlow starts the square average at one
  } else if (options.kind == "adam") {
    first_.assign(param_count, 0.0f);
    second_.assign(param_count, 0.0f);
  } else {
    throw std::invalid_argument("unknown optimizer '" + options.kind + "' (rmsprop or adam)");
  }
}

void Optimizer::Step(std::span<float> params, std::span<const float> grad, double learning_rate) {
  BeginStep();
  StepSlice(params, grad, learning_rate, 0, params.size());
}

void Optimizer::StepSlice(std::span<float> params, std::span<const float> grad,
                          double learning_rate, size_t begin, size_t end) {
  if (params.size() != second_.size() || grad.size() != params.size() || begin > end ||
      end > params.size())
    throw std::invalid_argument("Optimizer::Step: size mismatch");
  if (options_.kind == "rmsprop") {
    const float alpha = static_cast<float>(options_.rms_alpha);
    const float eps = static_cast<float>(options_.rms_eps);
    const float lr = static_cast<float>(learning_rate);
    for (size_t i = begin; i < end; ++i) {
      second_[i] = alpha * second_[i] + (1.0f - alpha) * grad[i] * grad[i];
      params[i] -= lr * grad[i] / std::sqrt(second_[i] + eps);
    }
    return;
  }
  const double b1 = options_.adam_beta1, b2 = options_.adam_beta2;
  const double correction1 = 1.0 - std::pow(b1, static_cast<double>(step_));
  const double correction2 = 1.0 - std::pow(b2, static_cast<double>(step_));
  const float step_size = static_cast<float>(learning_rate / correction1);
  const float sqrt_c2 = static_cast<float>(std::sqrt(correction2));
  const float eps = static_cast<float>(options_.adam_eps);
  for (size_t i = begin; i < end; ++i) {
    first_[i] = static_cast<float>(b1) * first_[i] + static_cast<float>(1.0 - b1) * grad[i];
    second_[i] =
        static_cast<float>(b2) * second_[i] + static_cast<float>(1.0 - b2) * grad[i] * grad[i];
    params[i] -= step_size * first_[i] / (std::sqrt(second_[i]) / sqrt_c2 + eps);
  }
}

void Optimizer::SetState(const std::string& kind, int64_t step, std::vector<float> first,
                         std::vector<float> second) {
  if (kind != options_.kind)
    throw std::invalid_argument("optimizer state is " + kind + ", configured " + options_.kind);
  if (second.size() != second_.size() || first.size() != first_.size() || step < 0)
    throw std::invalid_argument("optimizer state does not match the parameter count");
  step_ = step;
  first_ = std::move(first);
  second_ = std::move(second);
}

double ScheduledLearningRate(const std::string& schedule, double initial, int64_t env_steps,
                             int64_t total_env_steps) {
  if (schedule == "constant") return initial;
  const double progress =
      std::clamp(static_cast<double>(env_steps) / static_cast<double>(total_env_steps), 0.0, 1.0);
  return initial * (1.0 - progress);
}

}  // namespace dronerl
