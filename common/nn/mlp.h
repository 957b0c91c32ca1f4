// A multilayer perceptron over row-major float batches: x [B][in] -> hidden layers -> y [B][out],
// with a hand-written backward pass. The parameters live outside (a flat span the caller owns)
// so that actor and critic share one packed vector for the optimizer, the wire and checkpoints.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace dronerl {

using MatrixRM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVector = Eigen::Matrix<float, 1, Eigen::Dynamic>;

enum class Activation { kTanh, kRelu };
Activation ParseActivation(const std::string& name);  // "tanh" | "relu", else invalid_argument
const char* ActivationName(Activation activation);

// Fills weight matrices as torch.nn.init.orthogonal_ fills a torch weight [out][in]: QR of a
// Gaussian matrix, sign-fixed, times a gain. One filler draws its Gaussians from one
// distribution (which keeps a spare draw between calls), so a network's initialisation is one
// stream of the RNG.
class OrthogonalFiller {
 public:
  explicit OrthogonalFiller(std::mt19937_64& rng) : rng_(rng) {}
  // w [in][out], row stride ldw.
  void Fill(float* w, int in, int out, size_t ldw, double gain);

 private:
  std::mt19937_64& rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

class Mlp {
 public:
  // One affine layer's place in the flat parameter span: weight [in][out] row-major at
  // weight_offset, bias [out] at bias_offset.
  struct Layer {
    int in = 0;
    int out = 0;
    size_t weight_offset = 0;
    size_t bias_offset = 0;
  };

  // Activations of one forward pass, kept for Backward. Owned by the caller, reusable.
  struct Cache {
    // Post-activation of each hidden layer, and of the output layer when it is activated.
    std::vector<MatrixRM> hidden;
    // Backward's scratch, kept so that large batches do not allocate (and page-fault) anew
    // on every call.
    std::vector<MatrixRM> delta;  // dL/d(pre-activation) of each layer
  };

  Mlp() = default;
  // Layers in -> hidden[0] -> ... -> out; the activation follows every hidden layer, and the
  // output layer is linear unless `activate_output` (an encoder that feeds another layer).
  // `offset` is where this network starts in the shared parameter span.
  Mlp(int in, const std::vector<int>& hidden, int out, Activation activation, size_t offset = 0,
      bool activate_output = false);

  int in_size() const { return in_; }
  int out_size() const { return out_; }
  size_t param_count() const { return param_count_; }
  size_t offset() const { return offset_; }
  const std::vector<Layer>& layers() const { return layers_; }

  // Orthogonal weights (as torch.nn.init.orthogonal_: QR of a Gaussian matrix, sign-fixed),
  // gain `hidden_gain` on hidden layers and `output_gain` on the output layer; biases zero.
  void InitOrthogonal(std::span<float> params, double hidden_gain, double output_gain,
                      std::mt19937_64& rng) const;

  // y = f(x). `cache` may be null (inference). `params` is the whole shared span.
  void Forward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, MatrixRM* y,
               Cache* cache = nullptr) const;

  // Inference: y = f(x) row by row, each row's result independent of the others bit for bit
  // (common/nn/affine_rows.h). x [rows][in] with row stride ldx; y [rows][out] contiguous.
  void InferRows(std::span<const float> params, const float* x, size_t ldx, int rows,
                 float* y) const;

  // Given dL/dy for the forward pass that filled `cache` from `x`, ADDS dL/dparams into this
  // network's part of `grad` (same layout as params), and writes dL/dx when `dx` is given.
  void Backward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, Cache& cache,
                const Eigen::Ref<const MatrixRM>& dy, std::span<float> grad,
                MatrixRM* dx = nullptr) const;

 private:
  int in_ = 0;
  int out_ = 0;
  Activation activation_ = Activation::kTanh;
  bool activate_output_ = false;
  size_t offset_ = 0;
  size_t param_count_ = 0;
  std::vector<Layer> layers_;
};

}  // namespace dronerl
