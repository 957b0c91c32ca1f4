// One recurrent network of the actor-critic: an encoder MLP (every layer activated), a GRU
// core, and a linear head: x -> encoder -> h' = GRU(features, h) -> y = h' W + b. With no
// encoder layers the GRU reads x itself. Its parameters sit in the shared flat span in that
// order (encoder, core, head), from `offset`, as an Mlp's do.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "common/nn/gru.h"
#include "common/nn/mlp.h"

namespace dronerl {

class RecurrentNet {
 public:
  struct Cache {
    Mlp::Cache encoder;
    MatrixRM features;  // the encoder's output, the GRU's input
    Gru::Cache core;
    MatrixRM states;  // the GRU's state after every step, the head's input
    Mlp::Cache head;
    MatrixRM d_states, d_features;  // Backward's scratch
  };

  RecurrentNet() = default;
  RecurrentNet(int in, const std::vector<int>& encoder, int state, int out, Activation activation,
               size_t offset);

  int in_size() const { return in_; }
  int out_size() const { return head_.out_size(); }
  int state_size() const { return core_.state_size(); }
  size_t offset() const { return offset_; }
  size_t param_count() const;

  // The encoder's layers as the Mlp's (orthogonal, `hidden_gain`), the core's gates orthogonal
  // (gain 1), the head orthogonal with `output_gain`; biases zero.
  void InitOrthogonal(std::span<float> params, double hidden_gain, double output_gain,
                      std::mt19937_64& rng) const;

  // One step of `rows` rows, row-exact: x [rows][in] (stride ldx), h [rows][N] (stride ldh)
  // updated in place, y [rows][out] written when not null (null: only the state moves on).
  void StepRows(std::span<const float> params, const float* x, size_t ldx, int rows, float* h,
                size_t ldh, float* y) const;

  // B sequences, time-major x [T*B][in], h0 [B][N], reset [T*B] as Gru::Forward -> y [T*B][out];
  // the state after each step stays in cache->states.
  void Forward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x,
               const Eigen::Ref<const MatrixRM>& h0, std::span<const uint8_t> reset, MatrixRM* y,
               Cache* cache) const;

  // Given dL/dy for that Forward, ADDS dL/dparams into `grad`.
  void Backward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, Cache& cache,
                std::span<const uint8_t> reset, const Eigen::Ref<const MatrixRM>& dy,
                std::span<float> grad) const;

 private:
  int in_ = 0;
  size_t offset_ = 0;
  std::optional<Mlp> encoder_;  // absent: the GRU reads x
  Gru core_;
  Mlp head_;
};

}  // namespace dronerl
