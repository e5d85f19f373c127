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

// Dot products of C vectors with G consecutive weight rows (k floats each), pre[g * C + c]
// = dot + bias (unit-major: the C vectors' values of a unit are contiguous). Lane l sums
// x[q] w[q] for q = l mod 8 in order, the last step zero-padded when 8 does not divide k
// (a lane past the end adds +0); the lanes reduce ((l0 + l4) + (l1 + l5)) + ((l2 + l6) +
// (l3 + l7)). This is the scalar build of what the vector builds do.
template <int C, int G>
[[maybe_unused]] inline void dots_scalar(const float* const* x, const float* w, int k, const float* b, float* pre) {
  float lane[C][G][8] = {};
  for (int q = 0; q < k; q += 8) {
    const int r = std::min(8, k - q);
    for (int g = 0; g < G; ++g) {
      const float* wg = w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q;
      for (int c = 0; c < C; ++c) {
        for (int l = 0; l < 8; ++l) lane[c][g][l] += l < r ? x[c][q + l] * wg[l] : 0.f;
      }
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int g = 0; g < G; ++g) {
      const float* l = lane[c][g];
      pre[g * C + c] = (((l[0] + l[4]) + (l[1] + l[5])) + ((l[2] + l[6]) + (l[3] + l[7]))) + b[g];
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

// 8 floats from p as two halves, zero beyond the first r (r < 8: the last step of a row).
inline void load8_sse(const float* p, int r, __m128& lo, __m128& hi) {
  if (r >= 8) {
    lo = _mm_loadu_ps(p), hi = _mm_loadu_ps(p + 4);
    return;
  }
  float pad[8] = {};
  std::copy(p, p + r, pad);
  lo = _mm_loadu_ps(pad), hi = _mm_loadu_ps(pad + 4);
}

template <int C, int G>
inline void dots_sse(const float* const* x, const float* w, int k, const float* b, float* pre) {
  __m128 lo[C][G], hi[C][G];
  for (int c = 0; c < C; ++c) {
    for (int g = 0; g < G; ++g) lo[c][g] = hi[c][g] = _mm_setzero_ps();
  }
  for (int q = 0; q < k; q += 8) {
    const int r = k - q;
    __m128 wl[G], wh[G];
    for (int g = 0; g < G; ++g) load8_sse(w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q, r, wl[g], wh[g]);
    for (int c = 0; c < C; ++c) {
      __m128 xl, xh;
      load8_sse(x[c] + q, r, xl, xh);
      for (int g = 0; g < G; ++g) {
        lo[c][g] = _mm_add_ps(lo[c][g], _mm_mul_ps(xl, wl[g]));
        hi[c][g] = _mm_add_ps(hi[c][g], _mm_mul_ps(xh, wh[g]));
      }
    }
  }
  for (int c = 0; c < C; ++c) {
    for (int g = 0; g < G; ++g) pre[g * C + c] = reduce4_sse(_mm_add_ps(lo[c][g], hi[c][g])) + b[g];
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
  /* 8 floats from p, zero beyond the first r (r < 8: the last step of a row). */                     \
  __attribute__((target(TARGET))) inline __m256 load8_##SUFFIX(const float* p, int r) {                 \
    if (r >= 8) return _mm256_loadu_ps(p);                                                             \
    const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);                                   \
    return _mm256_maskload_ps(p, _mm256_cmpgt_epi32(_mm256_set1_epi32(r), lanes));                     \
  }                                                                                                    \
  /* The 8 lanes' reduction, as dots_scalar. */                                                        \
  __attribute__((target(TARGET))) inline float reduce8_##SUFFIX(__m256 lanes) {                        \
    return reduce4_sse(_mm_add_ps(_mm256_castps256_ps128(lanes), _mm256_extractf128_ps(lanes, 1)));    \
  }                                                                                                    \
  template <int C, int G>                                                                              \
  __attribute__((target(TARGET))) inline void dots_##SUFFIX(const float* const* x, const float* w, int k, \
                                                            const float* b, float* pre) {              \
    __m256 acc[C][G];                                                                                  \
    for (int c = 0; c < C; ++c) {                                                                      \
      for (int g = 0; g < G; ++g) acc[c][g] = _mm256_setzero_ps();                                     \
    }                                                                                                  \
    for (int q = 0; q < k; q += 8) {                                                                   \
      const int r = k - q;                                                                             \
      __m256 wv[G];                                                                                    \
      for (int g = 0; g < G; ++g)                                                                      \
        wv[g] = load8_##SUFFIX(w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q, r);   \
      for (int c = 0; c < C; ++c) {                                                                    \
        const __m256 xv = load8_##SUFFIX(x[c] + q, r);                                                 \
        for (int g = 0; g < G; ++g) acc[c][g] = _mm256_add_ps(acc[c][g], _mm256_mul_ps(xv, wv[g]));    \
      }                                                                                                \
    }                                                                                                  \
    for (int c = 0; c < C; ++c) {                                                                      \
      for (int g = 0; g < G; ++g) pre[g * C + c] = reduce8_##SUFFIX(acc[c][g]) + b[g];                 \
    }                                                                                                  \
  }

LABANSEG_AVX_KERNELS("avx2", avx2)
LABANSEG_AVX_KERNELS("avx2,avx512f,avx512vl", avx512)

// AVX-512 with two vectors per 512-bit register (lanes 0-7 vector c, 8-15 vector c + 1) and
// each weight row broadcast to both halves: every lane does what the 8-lane builds do, in
// half the instructions. C even; an odd C takes the 256-bit build above.
// GCC 12 warns, inside its own avx512fintrin.h, that the intrinsics' undefined pass-through
// operand "may be used uninitialized": a false positive, silenced for this function only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
template <int C, int G>
__attribute__((target("avx2,avx512f,avx512vl"))) inline void dots_zmm(const float* const* x, const float* w, int k,
                                                                      const float* b, float* pre) {
  if constexpr (C % 2 != 0) {
    dots_avx512<C, G>(x, w, k, b, pre);
  } else {
    constexpr int P = C / 2;
    __m512 acc[P][G];
    for (int p = 0; p < P; ++p) {
      for (int g = 0; g < G; ++g) acc[p][g] = _mm512_setzero_ps();
    }
    for (int q = 0; q < k; q += 8) {
      const int r = k - q;
      __m512 wv[G];
      for (int g = 0; g < G; ++g) {
        const __m256 row = load8_avx512(w + static_cast<std::size_t>(g) * static_cast<std::size_t>(k) + q, r);
        const __m512 wide = _mm512_zextps256_ps512(row);
        wv[g] = _mm512_shuffle_f32x4(wide, wide, 0x44);  // (row, row)
      }
      for (int p = 0; p < P; ++p) {
        const __m512 first = _mm512_zextps256_ps512(load8_avx512(x[2 * p] + q, r));
        const __m512 second = _mm512_zextps256_ps512(load8_avx512(x[2 * p + 1] + q, r));
        const __m512 xv = _mm512_shuffle_f32x4(first, second, 0x44);  // (vector 2p, vector 2p + 1)
        for (int g = 0; g < G; ++g) acc[p][g] = _mm512_add_ps(acc[p][g], _mm512_mul_ps(xv, wv[g]));
      }
    }
    for (int p = 0; p < P; ++p) {
      for (int g = 0; g < G; ++g) {
        const __m256 first = _mm512_castps512_ps256(acc[p][g]);
        const __m256 second = _mm512_castps512_ps256(_mm512_shuffle_f32x4(acc[p][g], acc[p][g], 0xEE));
        pre[g * C + 2 * p] = reduce8_avx512(first) + b[g];
        pre[g * C + 2 * p + 1] = reduce8_avx512(second) + b[g];
      }
    }
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

// Hidden units of every factor: the sum of H_f.
std::size_t hidden_total(const EffortModel& model) {
  std::size_t h = 0;
  for (int f = 0; f < kEffortFactorCount; ++f) h += static_cast<std::size_t>(model.hidden_count(static_cast<EffortFactor>(f)));
  return h;
}

// One classifier over a batch of C vectors: every factor's hidden pre-activations (unit-major,
// C values a unit, in blocks of up to 3 units sharing their x loads), one sigmoid over all of
// them, each output's sum in order from its bias (the C vectors side by side, so the loop over
// them vectorises), one sigmoid over the 12 C outputs, then each vector's 12 written out.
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
    for (; h + 3 <= hn; h += 3) DOTS<C, 3>(xf, w1 + static_cast<std::size_t>(h) * row, k, b1 + h, hidden_f + h * C); \
    for (; h + 2 <= hn; h += 2) DOTS<C, 2>(xf, w1 + static_cast<std::size_t>(h) * row, k, b1 + h, hidden_f + h * C); \
    for (; h < hn; ++h) DOTS<C, 1>(xf, w1 + static_cast<std::size_t>(h) * row, k, b1 + h, hidden_f + h * C);         \
    for (int c = 0; c < C; ++c) xf[c] += k;                                                           \
    hidden_f += C * hn;                                                                               \
  }                                                                                                   \
  SIGMOID(hidden, static_cast<int>(hidden_f - hidden));                                               \
  hidden_f = hidden;                                                                                  \
  for (int f = 0; f < kEffortFactorCount; ++f) {                                                      \
    const EffortNetView& net = nets[f];                                                               \
    const int hn = net.hidden;                                                                        \
    for (int e = 0; e < kEffortElementCount; ++e) {                                                   \
      const float* w2 = net.w2.data() + static_cast<std::size_t>(e) * static_cast<std::size_t>(hn);   \
      float acc[C];                                                                                   \
      for (int c = 0; c < C; ++c) acc[c] = net.b2[static_cast<std::size_t>(e)];                       \
      for (int j = 0; j < hn; ++j) {                                                                  \
        for (int c = 0; c < C; ++c) acc[c] += hidden_f[j * C + c] * w2[j];                            \
      }                                                                                               \
      for (int c = 0; c < C; ++c) outputs[(f * kEffortElementCount + e) * C + c] = acc[c];            \
    }                                                                                                 \
    hidden_f += C * hn;                                                                               \
  }                                                                                                   \
  SIGMOID(outputs, C * kEffortOutputCount);                                                           \
  for (int c = 0; c < C; ++c) {                                                                       \
    for (int o = 0; o < kEffortOutputCount; ++o) out12[c][o] = outputs[o * C + c];                   \
  }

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
  LABANSEG_CLASSIFY_BATCH_BODY(dots_zmm, sigmoid_avx512)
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
