// The Effort nets' inner loop (net_kernel.h): batched dot products and a vectorised sigmoid,
// with SSE2, AVX2 and AVX-512VL builds picked at run time and one scalar build elsewhere.
// Built with -ffp-contract=off (runtime/CMakeLists.txt): no build may fuse a multiply and an
// add, or the builds would disagree in the last bit.
#include "net_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

// x86-64 with GCC or clang: vector builds of the kernel, picked at run time.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LABANSEG_X86_KERNELS 1
#include <immintrin.h>
#endif

namespace labanseg::detail {
namespace {

// exp(x) = 2^n * e^r, n = round(x log2 e), r = x - n ln 2 (ln 2 in two parts), e^r by Cephes'
// expf polynomial. |x| <= 87 keeps 2^n a normal float and exp(x) finite; the sigmoid saturates
// long before (1 / (1 + e^87) ~ 1.6e-38).
constexpr float kExpClamp = 87.f;
constexpr float kLog2e = 1.44269504088896341f;
constexpr float kLn2Hi = 0.693359375f;
constexpr float kLn2Lo = -2.12194440e-4f;
constexpr float kExpP0 = 1.9875691500e-4f, kExpP1 = 1.3981999507e-3f, kExpP2 = 8.3334519073e-3f,
                kExpP3 = 4.1665795894e-2f, kExpP4 = 1.6666665459e-1f, kExpP5 = 5.0000001201e-1f;

// The scalar build, operation for operation as the vector ones (max/min as MAXPS/MINPS: a NaN
// becomes the bound; rounding to nearest even as CVTPS2DQ under the default MXCSR).
inline float exp_scalar(float x) {
  x = x > -kExpClamp ? x : -kExpClamp;
  x = x < kExpClamp ? x : kExpClamp;
  const float fn = std::nearbyint(x * kLog2e);
  float r = x - fn * kLn2Hi;
  r = r - fn * kLn2Lo;
  const float z = r * r;
  float y = kExpP0;
  y = y * r + kExpP1;
  y = y * r + kExpP2;
  y = y * r + kExpP3;
  y = y * r + kExpP4;
  y = y * r + kExpP5;
  y = y * z + r + 1.f;
  const std::uint32_t bits = static_cast<std::uint32_t>(static_cast<int>(fn) + 127) << 23;
  float two_n;
  std::memcpy(&two_n, &bits, sizeof two_n);
  return y * two_n;
}

// Sigmoid in place over n floats.
[[maybe_unused]] void sigmoid_scalar(float* v, int n) {
  for (int i = 0; i < n; ++i) v[i] = 1.f / (1.f + exp_scalar(-v[i]));
}

// Dot products of C vectors with G consecutive weight rows (k floats each), pre[c * stride + g]
// = dot + bias. The scalar build of the lane order the vector builds use.
template <int C, int G>
[[maybe_unused]] inline void dots_scalar(const float* const* x, const float* w, int k, const float* b, float* pre,
                                         int stride) {
  float lane[C][G][8] = {};
  int q = 0;
  for (; q + 8 <= k; q += 8) {
    for (int g = 0; g < G; ++g) {
      const float* wg = w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q;
      for (int c = 0; c < C; ++c) {
        for (int l = 0; l < 8; ++l) lane[c][g][l] += x[c][q + l] * wg[l];
      }
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int g = 0; g < G; ++g) {
      const float* wg = w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k);
      const float* l = lane[c][g];
      float tail = 0.f;
      for (int t = q; t < k; ++t) tail += x[c][t] * wg[t];
      pre[c * stride + g] = ((((l[0] + l[4]) + (l[1] + l[5])) + ((l[2] + l[6]) + (l[3] + l[7]))) + tail) + b[g];
    }
  }
}

#if defined(LABANSEG_X86_KERNELS)
// The 4-lane reduction of the vector builds: v = (l0 + l4, l1 + l5, l2 + l6, l3 + l7) ->
// (v0 + v1) + (v2 + v3), as dots_scalar.
inline float reduce4_sse(__m128 v) {
  const __m128 pairs = _mm_add_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtss_f32(_mm_add_ss(pairs, _mm_movehl_ps(pairs, pairs)));
}

inline __m128 exp_sse(__m128 x) {
  x = _mm_max_ps(x, _mm_set1_ps(-kExpClamp));
  x = _mm_min_ps(x, _mm_set1_ps(kExpClamp));
  const __m128i n = _mm_cvtps_epi32(_mm_mul_ps(x, _mm_set1_ps(kLog2e)));
  const __m128 fn = _mm_cvtepi32_ps(n);
  __m128 r = _mm_sub_ps(x, _mm_mul_ps(fn, _mm_set1_ps(kLn2Hi)));
  r = _mm_sub_ps(r, _mm_mul_ps(fn, _mm_set1_ps(kLn2Lo)));
  const __m128 z = _mm_mul_ps(r, r);
  __m128 y = _mm_set1_ps(kExpP0);
  y = _mm_add_ps(_mm_mul_ps(y, r), _mm_set1_ps(kExpP1));
  y = _mm_add_ps(_mm_mul_ps(y, r), _mm_set1_ps(kExpP2));
  y = _mm_add_ps(_mm_mul_ps(y, r), _mm_set1_ps(kExpP3));
  y = _mm_add_ps(_mm_mul_ps(y, r), _mm_set1_ps(kExpP4));
  y = _mm_add_ps(_mm_mul_ps(y, r), _mm_set1_ps(kExpP5));
  y = _mm_add_ps(_mm_add_ps(_mm_mul_ps(y, z), r), _mm_set1_ps(1.f));
  const __m128i two_n = _mm_slli_epi32(_mm_add_epi32(n, _mm_set1_epi32(127)), 23);
  return _mm_mul_ps(y, _mm_castsi128_ps(two_n));
}

inline __m128 sigmoid4_sse(__m128 x) {
  const __m128 e = exp_sse(_mm_xor_ps(x, _mm_set1_ps(-0.f)));
  return _mm_div_ps(_mm_set1_ps(1.f), _mm_add_ps(_mm_set1_ps(1.f), e));
}

void sigmoid_sse(float* v, int n) {
  int i = 0;
  for (; i + 4 <= n; i += 4) _mm_storeu_ps(v + i, sigmoid4_sse(_mm_loadu_ps(v + i)));
  if (i < n) {
    float pad[4] = {};
    std::copy(v + i, v + n, pad);
    _mm_storeu_ps(pad, sigmoid4_sse(_mm_loadu_ps(pad)));
    std::copy(pad, pad + (n - i), v + i);
  }
}

template <int C, int G>
inline void dots_sse(const float* const* x, const float* w, int k, const float* b, float* pre, int stride) {
  __m128 lo[C][G], hi[C][G];
  for (int c = 0; c < C; ++c) {
    for (int g = 0; g < G; ++g) lo[c][g] = hi[c][g] = _mm_setzero_ps();
  }
  int q = 0;
  for (; q + 8 <= k; q += 8) {
    __m128 wl[G], wh[G];
    for (int g = 0; g < G; ++g) {
      const float* wg = w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q;
      wl[g] = _mm_loadu_ps(wg), wh[g] = _mm_loadu_ps(wg + 4);
    }
    for (int c = 0; c < C; ++c) {
      const __m128 xl = _mm_loadu_ps(x[c] + q), xh = _mm_loadu_ps(x[c] + q + 4);
      for (int g = 0; g < G; ++g) {
        lo[c][g] = _mm_add_ps(lo[c][g], _mm_mul_ps(xl, wl[g]));
        hi[c][g] = _mm_add_ps(hi[c][g], _mm_mul_ps(xh, wh[g]));
      }
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int g = 0; g < G; ++g) {
      const float* wg = w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k);
      float tail = 0.f;
      for (int t = q; t < k; ++t) tail += x[c][t] * wg[t];
      pre[c * stride + g] = (reduce4_sse(_mm_add_ps(lo[c][g], hi[c][g])) + tail) + b[g];
    }
  }
}

// The AVX2 build; compiled twice, for AVX2 and for AVX-512VL (the same instructions, with 32
// vector registers instead of 16, so a batch's 12 accumulators never spill).
#define LABANSEG_AVX_KERNELS(TARGET, SUFFIX)                                                          \
  __attribute__((target(TARGET))) inline __m256 exp_##SUFFIX(__m256 x) {                               \
    x = _mm256_max_ps(x, _mm256_set1_ps(-kExpClamp));                                                  \
    x = _mm256_min_ps(x, _mm256_set1_ps(kExpClamp));                                                   \
    const __m256i n = _mm256_cvtps_epi32(_mm256_mul_ps(x, _mm256_set1_ps(kLog2e)));                    \
    const __m256 fn = _mm256_cvtepi32_ps(n);                                                          \
    __m256 r = _mm256_sub_ps(x, _mm256_mul_ps(fn, _mm256_set1_ps(kLn2Hi)));                            \
    r = _mm256_sub_ps(r, _mm256_mul_ps(fn, _mm256_set1_ps(kLn2Lo)));                                   \
    const __m256 z = _mm256_mul_ps(r, r);                                                             \
    __m256 y = _mm256_set1_ps(kExpP0);                                                                \
    y = _mm256_add_ps(_mm256_mul_ps(y, r), _mm256_set1_ps(kExpP1));                                    \
    y = _mm256_add_ps(_mm256_mul_ps(y, r), _mm256_set1_ps(kExpP2));                                    \
    y = _mm256_add_ps(_mm256_mul_ps(y, r), _mm256_set1_ps(kExpP3));                                    \
    y = _mm256_add_ps(_mm256_mul_ps(y, r), _mm256_set1_ps(kExpP4));                                    \
    y = _mm256_add_ps(_mm256_mul_ps(y, r), _mm256_set1_ps(kExpP5));                                    \
    y = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(y, z), r), _mm256_set1_ps(1.f));                     \
    const __m256i two_n = _mm256_slli_epi32(_mm256_add_epi32(n, _mm256_set1_epi32(127)), 23);         \
    return _mm256_mul_ps(y, _mm256_castsi256_ps(two_n));                                               \
  }                                                                                                    \
  __attribute__((target(TARGET))) inline __m256 sigmoid8_##SUFFIX(__m256 x) {                          \
    const __m256 e = exp_##SUFFIX(_mm256_xor_ps(x, _mm256_set1_ps(-0.f)));                             \
    return _mm256_div_ps(_mm256_set1_ps(1.f), _mm256_add_ps(_mm256_set1_ps(1.f), e));                  \
  }                                                                                                    \
  __attribute__((target(TARGET))) void sigmoid_##SUFFIX(float* v, int n) {                             \
    int i = 0;                                                                                         \
    for (; i + 8 <= n; i += 8) _mm256_storeu_ps(v + i, sigmoid8_##SUFFIX(_mm256_loadu_ps(v + i)));     \
    if (i < n) {                                                                                       \
      float pad[8] = {};                                                                               \
      std::copy(v + i, v + n, pad);                                                                    \
      _mm256_storeu_ps(pad, sigmoid8_##SUFFIX(_mm256_loadu_ps(pad)));                                  \
      std::copy(pad, pad + (n - i), v + i);                                                            \
    }                                                                                                  \
  }                                                                                                    \
  template <int C, int G>                                                                              \
  __attribute__((target(TARGET))) inline void dots_##SUFFIX(const float* const* x, const float* w, int k, \
                                                            const float* b, float* pre, int stride) {  \
    __m256 acc[C][G];                                                                                  \
    for (int c = 0; c < C; ++c) {                                                                      \
      for (int g = 0; g < G; ++g) acc[c][g] = _mm256_setzero_ps();                                     \
    }                                                                                                  \
    int q = 0;                                                                                         \
    for (; q + 8 <= k; q += 8) {                                                                       \
      __m256 wv[G];                                                                                    \
      for (int g = 0; g < G; ++g)                                                                      \
        wv[g] = _mm256_loadu_ps(w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q);     \
      for (int c = 0; c < C; ++c) {                                                                    \
        const __m256 xv = _mm256_loadu_ps(x[c] + q);                                                   \
        for (int g = 0; g < G; ++g) acc[c][g] = _mm256_add_ps(acc[c][g], _mm256_mul_ps(xv, wv[g]));    \
      }                                                                                                \
    }                                                                                                  \
    for (int c = 0; c < C; ++c) {                                                                      \
      for (int g = 0; g < G; ++g) {                                                                    \
        const float* wg = w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k);                \
        float tail = 0.f;                                                                              \
        for (int t = q; t < k; ++t) tail += x[c][t] * wg[t];                                           \
        const __m128 v = _mm_add_ps(_mm256_castps256_ps128(acc[c][g]), _mm256_extractf128_ps(acc[c][g], 1)); \
        pre[c * stride + g] = (reduce4_sse(v) + tail) + b[g];                                          \
      }                                                                                                \
    }                                                                                                  \
  }

LABANSEG_AVX_KERNELS("avx2", avx2)
LABANSEG_AVX_KERNELS("avx2,avx512f,avx512vl", avx512)
#endif

// Hidden units of every factor, summed in the expanded layout (factor-major, then vector, then
// unit): sum over f of C x H_f floats.
std::size_t hidden_total(const EffortModel& model) {
  std::size_t h = 0;
  for (int f = 0; f < kEffortFactorCount; ++f) h += static_cast<std::size_t>(model.hidden_count(static_cast<EffortFactor>(f)));
  return h;
}

// One classifier over a batch of C vectors: every factor's hidden pre-activations (C x H_f,
// in blocks of up to 3 units sharing their x loads), one sigmoid over all of them, each
// output's sum in order from its bias, one sigmoid over the C x 12 outputs.
#define LABANSEG_CLASSIFY_BATCH_BODY(DOTS, SIGMOID)                                                   \
  float* const hidden = scratch;                                                                      \
  float* const outputs = scratch + static_cast<std::size_t>(kNetBatch) * hidden_total(model);         \
  const float* xf[C];                                                                                 \
  for (int c = 0; c < C; ++c) xf[c] = x[c];                                                           \
  EffortNetView nets[kEffortFactorCount];                                                             \
  float* hidden_f = hidden;                                                                           \
  for (int f = 0; f < kEffortFactorCount; ++f) {                                                      \
    const EffortNetView& net = nets[f] = model.net(static_cast<EffortFactor>(f), shift);              \
    const int k = net.inputs, hn = net.hidden;                                                        \
    const float* w1 = net.w1.data();                                                                  \
    const float* b1 = net.b1.data();                                                                  \
    const std::size_t row = static_cast<std::size_t>(k);                                              \
    int h = 0;                                                                                        \
    for (; h + 3 <= hn; h += 3) DOTS<C, 3>(xf, w1 + static_cast<std::size_t>(h) * row, k, b1 + h, hidden_f + h, hn); \
    for (; h + 2 <= hn; h += 2) DOTS<C, 2>(xf, w1 + static_cast<std::size_t>(h) * row, k, b1 + h, hidden_f + h, hn); \
    for (; h < hn; ++h) DOTS<C, 1>(xf, w1 + static_cast<std::size_t>(h) * row, k, b1 + h, hidden_f + h, hn);         \
    for (int c = 0; c < C; ++c) xf[c] += k;                                                           \
    hidden_f += C * hn;                                                                               \
  }                                                                                                   \
  SIGMOID(hidden, static_cast<int>(hidden_f - hidden));                                               \
  hidden_f = hidden;                                                                                  \
  for (int f = 0; f < kEffortFactorCount; ++f) {                                                      \
    const EffortNetView& net = nets[f];                                                               \
    const int hn = net.hidden;                                                                        \
    for (int c = 0; c < C; ++c) {                                                                     \
      const float* hc = hidden_f + c * hn;                                                            \
      for (int e = 0; e < kEffortElementCount; ++e) {                                                 \
        const float* w2 = net.w2.data() + static_cast<std::size_t>(e) * static_cast<std::size_t>(hn); \
        float acc = net.b2[static_cast<std::size_t>(e)];                                              \
        for (int j = 0; j < hn; ++j) acc += hc[j] * w2[j];                                            \
        outputs[c * kEffortOutputCount + f * kEffortElementCount + e] = acc;                           \
      }                                                                                               \
    }                                                                                                 \
    hidden_f += C * hn;                                                                               \
  }                                                                                                   \
  SIGMOID(outputs, C * kEffortOutputCount);                                                           \
  for (int c = 0; c < C; ++c) std::copy(outputs + c * kEffortOutputCount, outputs + (c + 1) * kEffortOutputCount, out12[c]);

using ClassifyFn = void (*)(const EffortModel&, int, const float* const*, float* const*, float*);

template <int C>
[[maybe_unused]] void classify_scalar(const EffortModel& model, int shift, const float* const* x, float* const* out12,
                                      float* scratch) {
  LABANSEG_CLASSIFY_BATCH_BODY(dots_scalar, sigmoid_scalar)
}

#if defined(LABANSEG_X86_KERNELS)
template <int C>
void classify_sse(const EffortModel& model, int shift, const float* const* x, float* const* out12, float* scratch) {
  LABANSEG_CLASSIFY_BATCH_BODY(dots_sse, sigmoid_sse)
}
template <int C>
__attribute__((target("avx2"))) void classify_avx2(const EffortModel& model, int shift, const float* const* x,
                                                   float* const* out12, float* scratch) {
  LABANSEG_CLASSIFY_BATCH_BODY(dots_avx2, sigmoid_avx2)
}
template <int C>
__attribute__((target("avx2,avx512f,avx512vl"))) void classify_avx512(const EffortModel& model, int shift,
                                                                      const float* const* x, float* const* out12,
                                                                      float* scratch) {
  LABANSEG_CLASSIFY_BATCH_BODY(dots_avx512, sigmoid_avx512)
}
#endif

struct ClassifyFns {
  ClassifyFn one = nullptr;    // C = 1
  ClassifyFn batch = nullptr;  // C = kNetBatch
};

// The build for `isa`; {} when this machine or compiler has none.
ClassifyFns classify_fns(NetIsa isa) {
  switch (isa) {
    case NetIsa::kScalar:
      return {classify_scalar<1>, classify_scalar<kNetBatch>};
#if defined(LABANSEG_X86_KERNELS)
    case NetIsa::kSse2:
      return {classify_sse<1>, classify_sse<kNetBatch>};
    case NetIsa::kAvx2:
      if (__builtin_cpu_supports("avx2")) return {classify_avx2<1>, classify_avx2<kNetBatch>};
      return {};
    case NetIsa::kAvx512:
      if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512vl"))
        return {classify_avx512<1>, classify_avx512<kNetBatch>};
      return {};
#endif
    default:
      return {};
  }
}

ClassifyFns best_classify() {
  for (NetIsa isa : {NetIsa::kAvx512, NetIsa::kAvx2, NetIsa::kSse2}) {
    const ClassifyFns fns = classify_fns(isa);
    if (fns.one != nullptr) return fns;
  }
  return classify_fns(NetIsa::kScalar);
}

void run_batch(const ClassifyFns& fns, const EffortModel& model, int shift, const float* const* x, int count,
               float* const* out12, float* scratch) {
  if (count == kNetBatch) {
    fns.batch(model, shift, x, out12, scratch);
    return;
  }
  for (int c = 0; c < count; ++c) fns.one(model, shift, x + c, out12 + c, scratch);
}

}  // namespace

std::size_t net_scratch_size(const EffortModel& model) {
  return static_cast<std::size_t>(kNetBatch) * (hidden_total(model) + kEffortOutputCount);
}

void classify_batch(const EffortModel& model, int shift, const float* const* x, int count, float* const* out12,
                    float* scratch) {
  static const ClassifyFns fns = best_classify();
  run_batch(fns, model, shift, x, count, out12, scratch);
}

bool classify_batch_with(NetIsa isa, const EffortModel& model, int shift, const float* const* x, int count,
                         float* const* out12, float* scratch) {
  const ClassifyFns fns = classify_fns(isa);
  if (fns.one == nullptr) return false;
  run_batch(fns, model, shift, x, count, out12, scratch);
  return true;
}

float net_exp(float x) {
  return exp_scalar(x);
}

}  // namespace labanseg::detail
