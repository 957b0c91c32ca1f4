// Policy inference's arithmetic, row by row: y[r] = x[r] W + b and the activations, where every
// output element is one fixed sequence of IEEE float multiplies and adds (no fused multiply-add,
// no reassociation). So a row's result depends only on that row, bit for bit: not on how many
// rows share the call, nor where the row sits, nor whether the CPU runs SSE2, AVX2 or AVX-512.
// That is what makes a worker with E/2 envs act exactly as serial mode with E envs does, and
// one binary (the container image, say) act the same on every CPU it lands on. The learner's
// batched maths (Eigen) need no such promise: it always sees one batch layout.
#pragma once

#include <cstddef>

namespace dronerl {

// x [rows][in] with row stride ldx, w [in][out] row-major, b [out], y [rows][out] with row
// stride ldy (y must not alias x).
void AffineRows(const float* x, size_t ldx, int rows, int in, const float* w, const float* b,
                int out, float* y, size_t ldy);

// tanh by a rational approximation (Eigen's fast float tanh, a few ULP from std::tanh) whose
// arithmetic is the same on every lane; relu. In place over n floats.
void TanhInPlace(float* v, size_t n);
void ReluInPlace(float* v, size_t n);

}  // namespace dronerl
