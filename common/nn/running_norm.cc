// RunningNorm: Chan et al.'s parallel mean/variance update, as SB3's RunningMeanStd.
#include "common/nn/running_norm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dronerl {

RunningNorm::RunningNorm(int size, bool enabled, double clip)
    : enabled_(enabled), clip_(clip), mean_(size, 0.0), var_(size, 1.0) {
  if (size <= 0) throw std::invalid_argument("RunningNorm: size must be > 0");
  Refresh();
}

void RunningNorm::Refresh() {
  scale_.resize(mean_.size());
  offset_.resize(mean_.size());
  for (size_t i = 0; i < mean_.size(); ++i) {
    scale_[i] = static_cast<float>(1.0 / std::sqrt(var_[i] + kVarEpsilon));
    offset_[i] = static_cast<float>(mean_[i]);
  }
}

void RunningNorm::Update(std::span<const float> observations) {
  if (!enabled_) return;
  const size_t n = mean_.size();
  if (observations.size() % n != 0)
    throw std::invalid_argument("RunningNorm::Update: not a whole number of observations");
  const size_t rows = observations.size() / n;
  if (rows == 0) return;
  std::vector<double> batch_mean(n, 0.0), batch_var(n, 0.0);
  for (size_t r = 0; r < rows; ++r)
    for (size_t i = 0; i < n; ++i) batch_mean[i] += observations[r * n + i];
  for (size_t i = 0; i < n; ++i) batch_mean[i] /= static_cast<double>(rows);
  for (size_t r = 0; r < rows; ++r)
    for (size_t i = 0; i < n; ++i) {
      const double d = observations[r * n + i] - batch_mean[i];
      batch_var[i] += d * d;
    }
  const double batch_count = static_cast<double>(rows);
  const double total = count_ + batch_count;
  for (size_t i = 0; i < n; ++i) {
    batch_var[i] /= batch_count;  // population variance, as numpy's var
    const double delta = batch_mean[i] - mean_[i];
    const double m2 = var_[i] * count_ + batch_var[i] * batch_count +
                      delta * delta * count_ * batch_count / total;
    mean_[i] += delta * batch_count / total;
    var_[i] = m2 / total;
  }
  count_ = total;
  Refresh();
}

void RunningNorm::Normalize(std::span<const float> raw, std::span<float> out) const {
  const size_t n = mean_.size();
  if (raw.size() != out.size() || raw.size() % n != 0)
    throw std::invalid_argument("RunningNorm::Normalize: size mismatch");
  if (!enabled_) {
    if (out.data() != raw.data()) std::copy(raw.begin(), raw.end(), out.begin());
    return;
  }
  const float clip = static_cast<float>(clip_);
  for (size_t k = 0; k < raw.size(); ++k) {
    const size_t i = k % n;
    out[k] = std::clamp((raw[k] - offset_[i]) * scale_[i], -clip, clip);
  }
}

void RunningNorm::SetState(std::vector<double> mean, std::vector<double> var, double count) {
  if (mean.size() != mean_.size() || var.size() != mean_.size())
    throw std::invalid_argument("normaliser: expected " + std::to_string(mean_.size()) +
                                " means and variances");
  for (size_t i = 0; i < mean.size(); ++i)
    if (!std::isfinite(mean[i]) || !std::isfinite(var[i]) || var[i] < 0)
      throw std::invalid_argument("normaliser: non-finite mean or invalid variance");
  if (!std::isfinite(count) || count <= 0)
    throw std::invalid_argument("normaliser: count must be > 0");
  mean_ = std::move(mean);
  var_ = std::move(var);
  count_ = count;
  Refresh();
}

}  // namespace dronerl
