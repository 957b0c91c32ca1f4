// AffineRows and the activations. Compiled with -ffp-contract=off (common/CMakeLists.txt), so
// `a += x * w` is a multiply then an add on every path; target_clones picks AVX-512, AVX2 or the
// baseline at load time, and all three give the same bits.
#include "common/nn/affine_rows.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace dronerl {
namespace {

constexpr int kLanes = 16;  // outputs per register block
using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));

inline Lanes Load(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void Store(float* p, Lanes v) {
  std::memcpy(p, &v, sizeof v);
}

// R rows at once share each load of W. Element (r, j) is b[j] + x[r][0] w[0][j] + x[r][1]
// w[1][j] + ..., added left to right, in the vector blocks and the scalar tail alike.
template <int R>
[[gnu::always_inline]] inline void RowBlock(const float* x, size_t ldx, int in, const float* w,
                                            const float* b, int out, float* y, size_t ldy) {
  int j = 0;
  for (; j + kLanes <= out; j += kLanes) {
    Lanes acc[R];
    for (int r = 0; r < R; ++r) acc[r] = Load(b + j);
    for (int k = 0; k < in; ++k) {
      const Lanes wk = Load(w + static_cast<size_t>(k) * out + j);
      for (int r = 0; r < R; ++r) acc[r] += x[r * ldx + k] * wk;
    }
    for (int r = 0; r < R; ++r) Store(y + r * ldy + j, acc[r]);
  }
  for (; j < out; ++j) {
    float acc[R];
    for (int r = 0; r < R; ++r) acc[r] = b[j];
    for (int k = 0; k < in; ++k) {
      const float wk = w[static_cast<size_t>(k) * out + j];
      for (int r = 0; r < R; ++r) acc[r] += x[r * ldx + k] * wk;
    }
    for (int r = 0; r < R; ++r) y[r * ldy + j] = acc[r];
  }
}

}  // namespace

__attribute__((target_clones("avx512f", "avx2", "default"))) void AffineRows(
    const float* x, size_t ldx, int rows, int in, const float* w, const float* b, int out, float* y,
    size_t ldy) {
  int r = 0;
  for (; r + 4 <= rows; r += 4) RowBlock<4>(x + r * ldx, ldx, in, w, b, out, y + r * ldy, ldy);
  const float* xr = x + r * ldx;
  float* yr = y + r * ldy;
  switch (rows - r) {
    case 3:
      RowBlock<3>(xr, ldx, in, w, b, out, yr, ldy);
      break;
    case 2:
      RowBlock<2>(xr, ldx, in, w, b, out, yr, ldy);
      break;
    case 1:
      RowBlock<1>(xr, ldx, in, w, b, out, yr, ldy);
      break;
    default:
      break;
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void TanhInPlace(float* v, size_t n) {
  // Odd/even minimax polynomials, as in Eigen's generic_fast_tanh_float; beyond |x| = 7.9 the
  // float result is +-1 anyway.
  constexpr float kClamp = 7.90531110763549805f;
  constexpr float a1 = 4.89352455891786e-03f, a3 = 6.37261928875436e-04f,
                  a5 = 1.48572235717979e-05f, a7 = 5.12229709037114e-08f,
                  a9 = -8.60467152213735e-11f, a11 = 2.00018790482477e-13f,
                  a13 = -2.76076847742355e-16f;
  constexpr float b0 = 4.89352518554385e-03f, b2 = 2.26843463243900e-03f,
                  b4 = 1.18534705686654e-04f, b6 = 1.19825839466702e-06f;
  for (size_t i = 0; i < n; ++i) {
    const float x = std::clamp(v[i], -kClamp, kClamp);
    const float x2 = x * x;
    float p = x2 * a13 + a11;
    p = x2 * p + a9;
    p = x2 * p + a7;
    p = x2 * p + a5;
    p = x2 * p + a3;
    p = x2 * p + a1;
    p = x * p;
    float q = x2 * b6 + b4;
    q = x2 * q + b2;
    q = x2 * q + b0;
    // Near zero tanh(x) = x to float precision; the quotient would cost an ULP there.
    v[i] = std::fabs(v[i]) < 0.0004f ? v[i] : p / q;
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void ReluInPlace(float* v, size_t n) {
  for (size_t i = 0; i < n; ++i) v[i] = v[i] > 0.0f ? v[i] : 0.0f;
}

}  // namespace dronerl
