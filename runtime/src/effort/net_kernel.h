// The Effort nets' inner loop, shared by the offline shift ensemble and the stream segmenter
// (shift_ensemble.cpp), so that both compute the same numbers.
//
// One classifier (shift) of the model on up to kNetBatch standardised input vectors in the
// expanded layout (factor f's K_f inputs contiguous, after those of the factors before it).
// The batch shares every weight load among its vectors; each vector's arithmetic is the same
// whatever the batch size, the ISA build (SSE2, AVX2, AVX-512VL, scalar) or the thread:
//   - a hidden unit's dot product runs in 8 interleaved partial sums (lane l takes q = l mod 8,
//     in order; the last step zero-padded when 8 does not divide K_f), reduced ((l0 + l4) +
//     (l1 + l5)) + ((l2 + l6) + (l3 + l7)), + the bias; multiplies and adds are never fused
//     (the file builds with -ffp-contract=off);
//   - the sigmoid is 1 / (1 + exp(-x)) with net_exp() below, one algorithm in every build.
#pragma once

#include <cstddef>

#include "labanseg/runtime/effort_model.h"

namespace labanseg::detail {

// Most vectors one classify_batch() call takes.
constexpr int kNetBatch = 4;

// Floats of scratch classify_batch() needs (the batch's hidden and output pre-activations).
std::size_t net_scratch_size(const EffortModel& model);

// The 12 outputs of classifier `shift` for `count` (1..kNetBatch) vectors: x[c] points at
// vector c (expanded layout, sum of K_f floats), out12[c] receives its outputs
// (out12[c][3 * factor + element]). `scratch` holds net_scratch_size(model) floats.
void classify_batch(const EffortModel& model, int shift, const float* const* x, int count, float* const* out12,
                    float* scratch);

// The builds of the kernel, for tests: classify_batch() uses the widest one the machine has.
enum class NetIsa { kScalar, kSse2, kAvx2, kAvx512 };

// classify_batch() with the given build; false (nothing written) when this machine or
// compiler does not have it.
bool classify_batch_with(NetIsa isa, const EffortModel& model, int shift, const float* const* x, int count,
                         float* const* out12, float* scratch);

// exp(x) for x clamped to [-87, 87] (Cephes' single-precision polynomial, within one ulp of
// std::exp there): the scalar build of the sigmoid's exponential, for tests.
float net_exp(float x);

}  // namespace labanseg::detail
