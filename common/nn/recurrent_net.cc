// RecurrentNet: the encoder, the GRU core and the head chained, forwards and backwards.
#include "common/nn/recurrent_net.h"

#include <stdexcept>

namespace dronerl {
namespace {

// The encoder: every layer but the last a hidden layer of an Mlp, the last its activated output.
std::optional<Mlp> EncoderOf(int in, const std::vector<int>& layers, Activation activation,
                             size_t offset) {
  if (layers.empty()) return std::nullopt;
  const std::vector<int> hidden(layers.begin(), layers.end() - 1);
  return Mlp(in, hidden, layers.back(), activation, offset, /*activate_output=*/true);
}

}  // namespace

RecurrentNet::RecurrentNet(int in, const std::vector<int>& encoder, int state, int out,
                           Activation activation, size_t offset)
    : in_(in), offset_(offset), encoder_(EncoderOf(in, encoder, activation, offset)) {
  const size_t core_at = offset + (encoder_ ? encoder_->param_count() : 0);
  core_ = Gru(encoder_ ? encoder_->out_size() : in, state, core_at);
  head_ = Mlp(state, {}, out, activation, core_at + core_.param_count());
}

size_t RecurrentNet::param_count() const {
  return (encoder_ ? encoder_->param_count() : 0) + core_.param_count() + head_.param_count();
}

void RecurrentNet::InitOrthogonal(std::span<float> params, double hidden_gain, double output_gain,
                                  std::mt19937_64& rng) const {
  if (encoder_) encoder_->InitOrthogonal(params, hidden_gain, hidden_gain, rng);
  core_.InitOrthogonal(params, rng);
  head_.InitOrthogonal(params, output_gain, output_gain, rng);
}

void RecurrentNet::StepRows(std::span<const float> params, const float* x, size_t ldx, int rows,
                            float* h, size_t ldh, float* y) const {
  thread_local std::vector<float> features;
  const float* core_in = x;
  size_t core_ld = ldx;
  if (encoder_) {
    features.resize(static_cast<size_t>(rows) * encoder_->out_size());
    encoder_->InferRows(params, x, ldx, rows, features.data());
    core_in = features.data();
    core_ld = static_cast<size_t>(encoder_->out_size());
  }
  core_.StepRows(params, core_in, core_ld, rows, h, ldh);
  if (!y) return;
  // The head reads the states at stride ldh: InferRows takes a strided input.
  head_.InferRows(params, h, ldh, rows, y);
}

void RecurrentNet::Forward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x,
                           const Eigen::Ref<const MatrixRM>& h0, std::span<const uint8_t> reset,
                           MatrixRM* y, Cache* cache) const {
  Cache& c = *cache;
  if (encoder_) {
    encoder_->Forward(params, x, &c.features, &c.encoder);
    core_.Forward(params, c.features, h0, reset, &c.states, &c.core);
  } else {
    core_.Forward(params, x, h0, reset, &c.states, &c.core);
  }
  head_.Forward(params, c.states, y, &c.head);
}

void RecurrentNet::Backward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x,
                            Cache& c, std::span<const uint8_t> reset,
                            const Eigen::Ref<const MatrixRM>& dy, std::span<float> grad) const {
  head_.Backward(params, c.states, c.head, dy, grad, &c.d_states);
  if (!encoder_) {
    core_.Backward(params, x, c.core, reset, c.d_states, grad, nullptr);
    return;
  }
  core_.Backward(params, c.features, c.core, reset, c.d_states, grad, &c.d_features);
  encoder_->Backward(params, x, c.encoder, c.d_features, grad);
}

}  // namespace dronerl
