// Mlp: affine layers y = x W + b over row-major batches, tanh/relu between them.
#include "common/nn/mlp.h"

#include <stdexcept>

#include "common/nn/affine_rows.h"

namespace dronerl {
namespace {

using ConstMatMap = Eigen::Map<const MatrixRM>;
using MatMap = Eigen::Map<MatrixRM>;
using ConstRowMap = Eigen::Map<const RowVector>;
using RowMap = Eigen::Map<RowVector>;

void Activate(Activation activation, MatrixRM& m) {
  if (activation == Activation::kTanh) {
    m = m.array().tanh().matrix();
  } else {
    m = m.array().max(0.0f).matrix();
  }
}

// dL/dpre from dL/dpost, given the post-activation values.
void ActivationBackward(Activation activation, const MatrixRM& post, MatrixRM& d) {
  if (activation == Activation::kTanh) {
    d.array() *= (1.0f - post.array().square());
  } else {
    d.array() *= (post.array() > 0.0f).cast<float>();
  }
}

}  // namespace

Activation ParseActivation(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  throw std::invalid_argument("unknown activation '" + name + "' (tanh or relu)");
}

const char* ActivationName(Activation activation) {
  return activation == Activation::kTanh ? "tanh" : "relu";
}

Mlp::Mlp(int in, const std::vector<int>& hidden, int out, Activation activation, size_t offset,
         bool activate_output)
    : in_(in),
      out_(out),
      activation_(activation),
      activate_output_(activate_output),
      offset_(offset) {
  if (in <= 0 || out <= 0) throw std::invalid_argument("Mlp: sizes must be > 0");
  size_t at = offset;
  int prev = in;
  std::vector<int> sizes = hidden;
  sizes.push_back(out);
  for (int size : sizes) {
    if (size <= 0) throw std::invalid_argument("Mlp: hidden sizes must be > 0");
    Layer layer{prev, size, at, at + static_cast<size_t>(prev) * size};
    at = layer.bias_offset + size;
    layers_.push_back(layer);
    prev = size;
  }
  param_count_ = at - offset;
}

void OrthogonalFiller::Fill(float* w, int in, int out, size_t ldw, double gain) {
  // torch's weight is [out][in]; orthogonalise the taller orientation, then transpose back.
  const int rows = std::max(out, in);
  const int cols = std::min(out, in);
  Eigen::MatrixXd a(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) a(r, c) = normal_(rng_);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, cols);
  const Eigen::MatrixXd& r = qr.matrixQR();
  for (int c = 0; c < cols; ++c)
    if (r(c, c) < 0) q.col(c) *= -1.0;
  // w_torch [out][in]: q if out >= in, else q^T. Ours is its transpose, [in][out].
  const Eigen::MatrixXd t = (out >= in) ? Eigen::MatrixXd(q.transpose()) : q;
  Eigen::Map<MatrixRM, 0, Eigen::OuterStride<>> weight(w, in, out,
                                                       Eigen::OuterStride<>(static_cast<int>(ldw)));
  weight = (t * gain).cast<float>();
}

void Mlp::InitOrthogonal(std::span<float> params, double hidden_gain, double output_gain,
                         std::mt19937_64& rng) const {
  OrthogonalFiller filler(rng);
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const double gain = (l + 1 == layers_.size()) ? output_gain : hidden_gain;
    filler.Fill(params.data() + layer.weight_offset, layer.in, layer.out, layer.out, gain);
    RowMap(params.data() + layer.bias_offset, layer.out).setZero();
  }
}

void Mlp::Forward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, MatrixRM* y,
                  Cache* cache) const {
  if (x.cols() != in_) throw std::invalid_argument("Mlp::Forward: input width mismatch");
  Cache local;  // inference without a caller cache: activations die here
  Cache& c = cache ? *cache : local;
  c.hidden.resize(layers_.size() - (activate_output_ ? 0 : 1));
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    ConstMatMap w(params.data() + layer.weight_offset, layer.in, layer.out);
    ConstRowMap b(params.data() + layer.bias_offset, layer.out);
    const bool last = l + 1 == layers_.size();
    MatrixRM& target = last ? *y : c.hidden[l];
    if (l == 0) {
      target.noalias() = x * w;
    } else {
      target.noalias() = c.hidden[l - 1] * w;
    }
    target.rowwise() += b;
    if (!last) Activate(activation_, target);
  }
  if (activate_output_) {
    Activate(activation_, *y);
    c.hidden.back() = *y;
  }
}

void Mlp::InferRows(std::span<const float> params, const float* x, size_t ldx, int rows,
                    float* y) const {
  thread_local std::vector<float> ping, pong;  // hidden activations, reused across calls
  const float* input = x;
  size_t input_stride = ldx;
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const bool last = l + 1 == layers_.size();
    std::vector<float>& hidden = (l % 2 == 0) ? ping : pong;
    if (!last) hidden.resize(static_cast<size_t>(rows) * layer.out);
    float* target = last ? y : hidden.data();
    AffineRows(input, input_stride, rows, layer.in, params.data() + layer.weight_offset,
               params.data() + layer.bias_offset, layer.out, target, layer.out);
    if (last && !activate_output_) break;
    const size_t n = static_cast<size_t>(rows) * layer.out;
    if (activation_ == Activation::kTanh) {
      TanhInPlace(target, n);
    } else {
      ReluInPlace(target, n);
    }
    if (last) break;
    input = target;
    input_stride = layer.out;
  }
}

void Mlp::Backward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, Cache& cache,
                   const Eigen::Ref<const MatrixRM>& dy, std::span<float> grad,
                   MatrixRM* dx) const {
  cache.delta.resize(layers_.size());
  cache.delta.back() = dy;
  if (activate_output_) ActivationBackward(activation_, cache.hidden.back(), cache.delta.back());
  for (size_t l = layers_.size(); l-- > 0;) {
    const Layer& layer = layers_[l];
    const MatrixRM& d = cache.delta[l];
    MatMap gw(grad.data() + layer.weight_offset, layer.in, layer.out);
    RowMap gb(grad.data() + layer.bias_offset, layer.out);
    // Row by row in plain order: Eigen's colwise().sum() into an unaligned Map peels by the
    // destination's address, so its rounding would differ between processes.
    for (Eigen::Index r = 0; r < d.rows(); ++r) gb += d.row(r);
    if (l == 0) {
      gw.noalias() += x.transpose() * d;
      if (dx) {
        ConstMatMap w(params.data() + layer.weight_offset, layer.in, layer.out);
        dx->resize(d.rows(), layer.in);
        dx->noalias() = d * w.transpose();
      }
      break;
    }
    const MatrixRM& input = cache.hidden[l - 1];
    gw.noalias() += input.transpose() * d;
    ConstMatMap w(params.data() + layer.weight_offset, layer.in, layer.out);
    MatrixRM& d_in = cache.delta[l - 1];
    d_in.resize(d.rows(), layer.in);
    d_in.noalias() = d * w.transpose();
    ActivationBackward(activation_, input, d_in);
  }
}

}  // namespace dronerl
