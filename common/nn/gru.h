// A gated recurrent unit (torch.nn.GRUCell's equations, gates in torch's order r, z, n):
//   r = sigmoid(x Wi_r + bi_r + h Wh_r + bh_r)
//   z = sigmoid(x Wi_z + bi_z + h Wh_z + bh_z)
//   n = tanh(x Wi_n + bi_n + r * (h Wh_n + bh_n))
//   h' = (1 - z) * n + z * h
// with sigmoid(v) = (1 + tanh(v / 2)) / 2, so that inference needs only the row-exact tanh of
// common/nn/affine_rows.h. Parameters live in the caller's flat span, as the Mlp's do: Wi
// [in][3N] row-major, bi [3N], Wh [N][3N], bh [3N], where N is the state size.
//
// Two ways through it: StepRows, one step for a batch of rows with every row's bits its own
// (inference, as Mlp::InferRows); and Forward/Backward over B sequences of T steps at once,
// time-major (row t * B + b), for truncated back-propagation through time in the A2C update.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "common/nn/mlp.h"

namespace dronerl {

class Gru {
 public:
  // Activations of one sequence forward pass, kept for Backward; reusable.
  struct Cache {
    Eigen::Index sequences = 0;  // B
    MatrixRM input_gates;        // [T*B][3N]: x Wi + bi
    MatrixRM previous;           // [T*B][N]: the state each step started from
    MatrixRM r, z, n;            // [T*B][N]
    MatrixRM hidden_n;           // [T*B][N]: h Wh_n + bh_n
    // Backward's scratch.
    MatrixRM d_input_gates, d_hidden_gates, d_state, d_previous;
  };

  Gru() = default;
  Gru(int in, int state, size_t offset);

  int in_size() const { return in_; }
  int state_size() const { return state_; }
  size_t offset() const { return offset_; }
  size_t param_count() const { return static_cast<size_t>(in_ + state_ + 2) * 3 * state_; }
  size_t input_weight_offset() const { return offset_; }
  size_t input_bias_offset() const { return offset_ + static_cast<size_t>(in_) * 3 * state_; }
  size_t state_weight_offset() const { return input_bias_offset() + 3 * state_; }
  size_t state_bias_offset() const { return state_weight_offset() + 3 * state_ * state_; }

  // Each gate's input and state weights orthogonal (gain 1), biases zero.
  void InitOrthogonal(std::span<float> params, std::mt19937_64& rng) const;

  // One step for `rows` rows, in place: h [rows][N] (row stride ldh) becomes h'. x [rows][in]
  // with row stride ldx. Every output bit depends only on its own row.
  void StepRows(std::span<const float> params, const float* x, size_t ldx, int rows, float* h,
                size_t ldh) const;

  // B sequences of T = x.rows() / B steps: x [T*B][in] time-major, h0 [B][N] the states before
  // step 0, reset [T*B] (1: the state is zeroed before that step, an episode began) -> the
  // state after every step, states [T*B][N].
  void Forward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x,
               const Eigen::Ref<const MatrixRM>& h0, std::span<const uint8_t> reset,
               MatrixRM* states, Cache* cache) const;

  // Given dL/dstates for the Forward that filled `cache`, ADDS dL/dparams into `grad` and,
  // when `dx` is given, writes dL/dx [T*B][in]. No gradient flows into h0 or across a reset
  // (truncated back-propagation through time).
  void Backward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, Cache& cache,
                std::span<const uint8_t> reset, const Eigen::Ref<const MatrixRM>& d_states,
                std::span<float> grad, MatrixRM* dx) const;

 private:
  int in_ = 0;
  int state_ = 0;
  size_t offset_ = 0;
};

}  // namespace dronerl
