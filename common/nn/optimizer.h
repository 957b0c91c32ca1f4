// First-order optimizers over one flat parameter vector: RMSprop with TensorFlow's epsilon
// placement (SB3's RMSpropTFLike) and Adam; plus the constant/linear learning-rate schedule.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace dronerl {

struct OptimizerOptions {
  std::string kind = "rmsprop";  // "rmsprop" | "adam"
  double rms_alpha = 0.99;
  double rms_eps = 1e-5;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_eps = 1e-8;
};

class Optimizer {
 public:
  Optimizer(const OptimizerOptions& options, size_t param_count);

  // One step: params -= lr * update(grad). RMSprop (TF-like): s = alpha s + (1-alpha) g^2
  // with s starting at 1, p -= lr g / sqrt(s + eps). Adam: bias-corrected m and v,
  // p -= lr m_hat / (sqrt(v_hat) + eps). Not thread-safe.
  void Step(std::span<float> params, std::span<const float> grad, double learning_rate);

  // The same step in pieces, for several threads: BeginStep once, then StepSlice over
  // disjoint [begin, end) ranges that cover the parameters (elementwise, so any split gives
  // the same bits). Step = BeginStep + StepSlice(0, size).
  void BeginStep() { ++step_; }
  void StepSlice(std::span<float> params, std::span<const float> grad, double learning_rate,
                 size_t begin, size_t end);

  const std::string& kind() const { return options_.kind; }
  int64_t step_count() const { return step_; }
  const std::vector<float>& first_moment() const { return first_; }    // Adam's m
  const std::vector<float>& second_moment() const { return second_; }  // s or v

  // Restores a saved state; throws std::invalid_argument when kind or sizes differ.
  void SetState(const std::string& kind, int64_t step, std::vector<float> first,
                std::vector<float> second);

 private:
  OptimizerOptions options_;
  int64_t step_ = 0;
  std::vector<float> first_;
  std::vector<float> second_;
};

// SB3's schedules: "constant" -> initial; "linear" -> initial * (1 - progress), progress =
// env_steps / total_env_steps clamped to [0, 1].
double ScheduledLearningRate(const std::string& schedule, double initial, int64_t env_steps,
                             int64_t total_env_steps);

}  // namespace dronerl
