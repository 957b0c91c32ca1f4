// Gru: the cell's row-exact step, and its forward and backward passes through time. Compiled
// with -ffp-contract=off (common/nn/CMakeLists.txt), as affine_rows.cc is, so StepRows' gate
// arithmetic is the same IEEE operations on every CPU.
#include "common/nn/gru.h"

#include <stdexcept>

#include "common/nn/affine_rows.h"

namespace dronerl {
namespace {

using ConstMatMap = Eigen::Map<const MatrixRM>;
using ConstRowMap = Eigen::Map<const RowVector>;
using MatMap = Eigen::Map<MatrixRM>;
using RowMap = Eigen::Map<RowVector>;

// sigmoid(v) = (1 + tanh(v / 2)) / 2, elementwise over an Eigen expression.
template <class A>
auto Sigmoid(const A& a) {
  return 0.5f * ((0.5f * a).tanh() + 1.0f);
}

}  // namespace

Gru::Gru(int in, int state, size_t offset) : in_(in), state_(state), offset_(offset) {
  if (in <= 0 || state <= 0) throw std::invalid_argument("Gru: sizes must be > 0");
}

void Gru::InitOrthogonal(std::span<float> params, std::mt19937_64& rng) const {
  OrthogonalFiller filler(rng);
  const size_t gates = 3 * static_cast<size_t>(state_);
  for (int g = 0; g < 3; ++g) {
    filler.Fill(params.data() + input_weight_offset() + g * state_, in_, state_, gates, 1.0);
    filler.Fill(params.data() + state_weight_offset() + g * state_, state_, state_, gates, 1.0);
  }
  RowMap(params.data() + input_bias_offset(), 3 * state_).setZero();
  RowMap(params.data() + state_bias_offset(), 3 * state_).setZero();
}

void Gru::StepRows(std::span<const float> params, const float* x, size_t ldx, int rows, float* h,
                   size_t ldh) const {
  thread_local std::vector<float> input_gates, state_gates, scratch;
  const int n = state_;
  const size_t gates = 3 * static_cast<size_t>(n);
  input_gates.resize(static_cast<size_t>(rows) * gates);
  state_gates.resize(static_cast<size_t>(rows) * gates);
  scratch.resize(3 * static_cast<size_t>(n));
  AffineRows(x, ldx, rows, in_, params.data() + input_weight_offset(),
             params.data() + input_bias_offset(), static_cast<int>(gates), input_gates.data(),
             gates);
  AffineRows(h, ldh, rows, n, params.data() + state_weight_offset(),
             params.data() + state_bias_offset(), static_cast<int>(gates), state_gates.data(),
             gates);
  float* half = scratch.data();                               // [2N]: tanh(pre / 2) of r then z
  float* cand = scratch.data() + 2 * static_cast<size_t>(n);  // [N]: n
  for (int row = 0; row < rows; ++row) {
    const float* gi = input_gates.data() + row * gates;
    const float* gh = state_gates.data() + row * gates;
    for (int j = 0; j < 2 * n; ++j) half[j] = 0.5f * (gi[j] + gh[j]);
    TanhInPlace(half, 2 * static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) {
      const float r = 0.5f * (half[j] + 1.0f);
      cand[j] = gi[2 * n + j] + r * gh[2 * n + j];
    }
    TanhInPlace(cand, n);
    float* hr = h + row * ldh;
    for (int j = 0; j < n; ++j) {
      const float z = 0.5f * (half[n + j] + 1.0f);
      hr[j] = (1.0f - z) * cand[j] + z * hr[j];
    }
  }
}

void Gru::Forward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x,
                  const Eigen::Ref<const MatrixRM>& h0, std::span<const uint8_t> reset,
                  MatrixRM* states, Cache* cache) const {
  const Eigen::Index b = h0.rows(), n = state_;
  if (x.cols() != in_ || h0.cols() != n || b == 0 || x.rows() % b != 0 ||
      reset.size() != static_cast<size_t>(x.rows()))
    throw std::invalid_argument("Gru::Forward: size mismatch");
  const Eigen::Index steps = x.rows() / b;
  Cache& c = *cache;
  c.sequences = b;
  ConstMatMap wi(params.data() + input_weight_offset(), in_, 3 * n);
  ConstRowMap bi(params.data() + input_bias_offset(), 3 * n);
  ConstMatMap wh(params.data() + state_weight_offset(), n, 3 * n);
  ConstRowMap bh(params.data() + state_bias_offset(), 3 * n);
  c.input_gates.noalias() = x * wi;
  c.input_gates.rowwise() += bi;
  states->resize(x.rows(), n);
  c.previous.resize(x.rows(), n);
  c.r.resize(x.rows(), n);
  c.z.resize(x.rows(), n);
  c.n.resize(x.rows(), n);
  c.hidden_n.resize(x.rows(), n);
  MatrixRM& gh = c.d_hidden_gates;  // scratch: h Wh + bh of one step
  for (Eigen::Index t = 0; t < steps; ++t) {
    auto prev = c.previous.middleRows(t * b, b);
    if (t == 0) {
      prev = h0;
    } else {
      prev = states->middleRows((t - 1) * b, b);
    }
    for (Eigen::Index e = 0; e < b; ++e)
      if (reset[t * b + e]) prev.row(e).setZero();
    gh.noalias() = prev * wh;
    gh.rowwise() += bh;
    const auto gi = c.input_gates.middleRows(t * b, b);
    auto r = c.r.middleRows(t * b, b);
    auto z = c.z.middleRows(t * b, b);
    auto cand = c.n.middleRows(t * b, b);
    r = Sigmoid(gi.leftCols(n).array() + gh.leftCols(n).array()).matrix();
    z = Sigmoid(gi.middleCols(n, n).array() + gh.middleCols(n, n).array()).matrix();
    c.hidden_n.middleRows(t * b, b) = gh.rightCols(n);
    cand = (gi.rightCols(n).array() + r.array() * gh.rightCols(n).array()).tanh().matrix();
    states->middleRows(t * b, b) =
        ((1.0f - z.array()) * cand.array() + z.array() * prev.array()).matrix();
  }
}

void Gru::Backward(std::span<const float> params, const Eigen::Ref<const MatrixRM>& x, Cache& c,
                   std::span<const uint8_t> reset, const Eigen::Ref<const MatrixRM>& d_states,
                   std::span<float> grad, MatrixRM* dx) const {
  const Eigen::Index rows = x.rows(), n = state_, b = c.sequences;
  if (b == 0 || d_states.rows() != rows || d_states.cols() != n || c.previous.rows() != rows ||
      reset.size() != static_cast<size_t>(rows))
    throw std::invalid_argument("Gru::Backward: size mismatch");
  const Eigen::Index steps = rows / b;
  ConstMatMap wi(params.data() + input_weight_offset(), in_, 3 * n);
  ConstMatMap wh(params.data() + state_weight_offset(), n, 3 * n);
  MatMap gwi(grad.data() + input_weight_offset(), in_, 3 * n);
  RowMap gbi(grad.data() + input_bias_offset(), 3 * n);
  MatMap gwh(grad.data() + state_weight_offset(), n, 3 * n);
  RowMap gbh(grad.data() + state_bias_offset(), 3 * n);
  c.d_input_gates.resize(rows, 3 * n);
  c.d_hidden_gates.resize(b, 3 * n);
  c.d_state.setZero(b, n);  // dL/dh flowing back from step t + 1
  MatrixRM& dgh = c.d_hidden_gates;
  for (Eigen::Index t = steps; t-- > 0;) {
    const Eigen::Index at = t * b;
    const auto prev = c.previous.middleRows(at, b).array();
    const auto r = c.r.middleRows(at, b).array();
    const auto z = c.z.middleRows(at, b).array();
    const auto cand = c.n.middleRows(at, b).array();
    c.d_previous = d_states.middleRows(at, b) + c.d_state;  // dL/dh' of this step
    const auto dh = c.d_previous.array();
    auto dgi = c.d_input_gates.middleRows(at, b);
    // dn_pre = dh (1 - z)(1 - n^2); dz_pre = dh (h - n) z (1 - z); dr_pre = dn_pre hn r (1 - r).
    dgi.rightCols(n) = (dh * (1.0f - z) * (1.0f - cand.square())).matrix();
    dgi.middleCols(n, n) = (dh * (prev - cand) * z * (1.0f - z)).matrix();
    dgi.leftCols(n) =
        (dgi.rightCols(n).array() * c.hidden_n.middleRows(at, b).array() * r * (1.0f - r)).matrix();
    dgh.leftCols(2 * n) = dgi.leftCols(2 * n);
    dgh.rightCols(n) = (dgi.rightCols(n).array() * r).matrix();
    gwh.noalias() += c.previous.middleRows(at, b).transpose() * dgh;
    // Row by row in plain order (as Mlp::Backward's biases): the same bits in every process.
    for (Eigen::Index e = 0; e < b; ++e) gbh += dgh.row(e);
    c.d_state = (dh * z).matrix();
    c.d_state.noalias() += dgh * wh.transpose();
    for (Eigen::Index e = 0; e < b; ++e)
      if (reset[at + e]) c.d_state.row(e).setZero();  // the state was zeroed: no gradient back
  }
  gwi.noalias() += x.transpose() * c.d_input_gates;
  for (Eigen::Index row = 0; row < rows; ++row) gbi += c.d_input_gates.row(row);
  if (dx) {
    dx->resize(rows, in_);
    dx->noalias() = c.d_input_gates * wi.transpose();
  }
}

}  // namespace dronerl
