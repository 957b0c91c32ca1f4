// Running mean/variance of raw observations and the clipped normalisation derived from it
// (SB3's RunningMeanStd + VecNormalize): the learner updates it from each batch's raw
// observations; it travels with the weights, so every place a policy runs normalises alike.
#pragma once

#include <span>
#include <vector>

namespace dronerl {

class RunningNorm {
 public:
  static constexpr double kInitialCount = 1e-4;  // SB3's epsilon count: the first batch dominates
  static constexpr double kVarEpsilon = 1e-8;

  RunningNorm() = default;
  // `enabled` false makes Normalize a plain copy (and Update a no-op).
  RunningNorm(int size, bool enabled, double clip);

  int size() const { return static_cast<int>(mean_.size()); }
  bool enabled() const { return enabled_; }
  double clip() const { return clip_; }
  double count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& var() const { return var_; }

  // Folds `rows` observations ([rows][size], raw) into the statistics (parallel algorithm).
  void Update(std::span<const float> observations);

  // out = clip((raw - mean) / sqrt(var + 1e-8), -clip, clip), [rows][size]; may alias.
  void Normalize(std::span<const float> raw, std::span<float> out) const;

  // Replaces the statistics (from a snapshot). Throws std::invalid_argument on a size
  // mismatch, negative or non-finite values.
  void SetState(std::vector<double> mean, std::vector<double> var, double count);

  bool operator==(const RunningNorm&) const = default;

 private:
  bool enabled_ = true;
  double clip_ = 10.0;
  double count_ = kInitialCount;
  std::vector<double> mean_;
  std::vector<double> var_;
  std::vector<float> scale_;   // cached 1 / sqrt(var + eps)
  std::vector<float> offset_;  // cached mean
  void Refresh();
};

}  // namespace dronerl
