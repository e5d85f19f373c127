// The shift ensemble's disagreement over candidate segments (paper 4.2, Eq. 1-2; DESIGN.md
// method steps 8 and 11).
//
// For a candidate segment [a, b] (30 Hz frames, inclusive) classifier (i, j) of the model reads
// frames [a+i, b+j]; x_ij is its 12-vector, m the mean over the (2s+1)^2 classifiers, and the
// deviation d(a, b) = mean over (i, j) of |m - x_ij|_1. Low deviation = the classifiers agree =
// the paper's evidence that [a, b] is a whole motion.
//
// Cost. The candidates are processed in blocks: a block's distinct frame ranges (the features
// of a range are computed once however many of the block's classifiers read it, through one
// FeaturePlan of the model's inputs), standardised, then every classifier over the block, then
// Eq. 1-2; the block's feature matrix is a worker's reused scratch, the whole take's is never
// built. Work is split over `threads` threads by block; every number depends only on its own
// range and candidate, so results do not depend on the thread count or the block size.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/feature_bank.h"
#include "labanseg/runtime/large_page_allocator.h"
#include "labanseg/runtime/span.h"
#include "labanseg/runtime/status.h"

namespace labanseg {

struct CandidateSpan {
  int first = 0;  // 30 Hz frames, inclusive
  int last = 0;
};

struct EnsembleResult {
  std::vector<float> deviation;     // one per candidate (Eq. 1)
  std::vector<float> mean_outputs;  // 12 per candidate (Eq. 2), factor-major
  std::vector<float> unshifted;     // 12 per candidate: classifier (0, 0)
  // One per candidate: ensemble_label_agreement() (the share of classifiers that pick the
  // mean's Effort element, over the 4 factors), in [0, 1].
  std::vector<float> label_agreement;
};

// How inputs are standardised before the nets (EffortModel::standardization()).
enum class EnsembleStandardization {
  kModelDefault,  // per-group models: over the candidates' unshifted windows; else training stats
  kCandidates,    // over the candidates' unshifted windows (test-time standardisation)
  kTraining,      // with the model's training mean/std
};

// The raw features (before standardisation) of frame ranges of one limb track, kept from one
// evaluate_shift_ensemble() call to the next, so that a new set of candidates -- an editor
// moving the pruned search's speed threshold adds or drops a few boundaries -- computes only
// the ranges no earlier call on the same track computed. The numbers are the same bits with or
// without it (a range's features depend on the range and the track only).
//
// One cache serves one limb track and one model: the caller keys it (the ensemble clears it
// when the track's length, padding or the model's input count differ from what it holds, but
// cannot tell two tracks of the same length apart). Memory: the model's inputs (expanded,
// 740 floats for the shipped model, ~3 KB) a range, in blocks of 1,024 ranges; after a call,
// the oldest blocks are dropped while it holds more than max_bytes (the newest block stays
// whatever its size). Not for concurrent calls.
class RangeFeatureCache {
 public:
  explicit RangeFeatureCache(std::size_t max_bytes = std::size_t{128} << 20) : max_bytes_(max_bytes) {}
  RangeFeatureCache(const RangeFeatureCache&) = delete;
  RangeFeatureCache& operator=(const RangeFeatureCache&) = delete;

  static constexpr std::size_t kBlockRows = 1024;  // rows per block (the unit of the budget)

  std::size_t ranges() const { return count_; }
  std::size_t bytes() const;
  // Rows it can take in new blocks before the budget would drop old ones.
  std::size_t free_rows() const;
  void clear();

  // For evaluate_shift_ensemble(). The row of (first, last), nullptr when not kept.
  const float* find(int first, int last) const;
  // Empties the cache unless it holds rows of `width` floats for a bank of this shape.
  void bind(int frame_count, int pad_frames, std::size_t width);

  // Rows one worker computes during a call, in blocks that never move; the cache adopts the
  // blocks after the call (adopt()), so nothing is copied twice.
  struct Block {
    float* rows = nullptr;             // kBlockRows x width floats, on large pages
    std::vector<std::uint64_t> keys;   // one per row used, in order
  };
  class Staging {
   public:
    Staging() = default;
    Staging(Staging&&) noexcept = default;
    Staging& operator=(Staging&&) noexcept = default;
    ~Staging();
    // Room for the raw row of (first, last), `width` floats (the bound width).
    float* add(int first, int last);

   private:
    friend class RangeFeatureCache;
    std::size_t width_ = 0;
    std::vector<Block> blocks_;
  };
  Staging staging() const;
  // Indexes `staged`'s rows (a range already kept stays as it was), then drops the oldest
  // blocks while the cache holds more than max_bytes.
  void adopt(Staging&& staged);

  ~RangeFeatureCache();

 private:
  static std::size_t block_bytes(std::size_t width);
  static void free_block(Block& b, std::size_t width);
  // Where each kept range's row is: a table over (first frame, length) for ranges shorter than
  // kDirectLengths frames (one load per lookup, the editor's hot path), a map for the others.
  static constexpr int kDirectLengths = 256;
  static constexpr std::size_t kMaxDirectBytes = std::size_t{32} << 20;
  std::ptrdiff_t direct_index(int first, int last) const;  // -1: outside the table
  std::ptrdiff_t direct_index(std::uint64_t key) const;
  void insert(std::uint64_t key, const float* row);  // keeps a row already there
  void erase_if_in(std::uint64_t key, const float* begin, const float* end);
  std::vector<const float*> direct_;  // (first + pad) x kDirectLengths
  int direct_frames_ = 0;
  std::unordered_map<std::uint64_t, const float*> index_;
  std::size_t count_ = 0;  // ranges kept (table and map)
  std::vector<Block> blocks_;  // oldest first
  std::size_t width_ = 0, max_bytes_ = 0;
  int frame_count_ = -1, pad_frames_ = -1;
};

struct EnsembleOptions {
  EnsembleStandardization standardization = EnsembleStandardization::kModelDefault;
  int threads = 1;              // >= 1
  // Most candidates per block (fewer when that balances the threads better); a block's
  // scratch is at most this x (2s+1)^2 ranges x the model's inputs floats.
  int chunk_candidates = 1024;
  // When given, ranges it holds are not recomputed and the ranges this call computes are added
  // to it (see RangeFeatureCache). nullptr: every range is computed.
  RangeFeatureCache* cache = nullptr;
  // When given and it becomes true, the call stops before its next block of candidates and
  // returns kCancelled; `out` is then incomplete (the rows it computed stay in `cache`).
  const std::atomic<bool>* cancel = nullptr;
};

// Evaluates every candidate of one limb track. `bank` must be prepared with
// pad_frames >= model.max_shift() (ranges reach s frames beyond a candidate). Allocates (an
// offline and per-take call, not a per-frame one). Returns kInvalidArgument for an empty
// model, a candidate shorter than 2 frames or reaching beyond the padding; kVersionMismatch
// when the model was built for another feature bank.
Status evaluate_shift_ensemble(const EffortModel& model, const FeatureBank& bank,
                               Span<const CandidateSpan> candidates, const EnsembleOptions& options,
                               EnsembleResult& out);

// Computes into `cache` the raw features of every range the classifiers of `candidates` would
// read and the cache does not hold yet, without running the nets: an editor warms the cache
// with the candidates a slider may reach next, so that evaluate_shift_ensemble() on them then
// only reads rows. On `threads` threads; stops early (keeping what it computed, returning kOk)
// when `cancel` becomes true. `computed` (optional) receives how many ranges it computed. The
// cache's byte budget is kept without dropping anything: the call stops adding rows before
// the budget is reached. Errors as there.
Status fill_range_cache(const EffortModel& model, const FeatureBank& bank, Span<const CandidateSpan> candidates,
                        int threads, RangeFeatureCache& cache, const std::atomic<bool>* cancel = nullptr,
                        std::size_t* computed = nullptr);

// Test-time standardiser over the unshifted windows of `candidates` (the model's inputs):
// population mean and std, in one pass over blocks of candidates (memory: one block's
// features, however many candidates).
Status candidate_standardizer(const EffortModel& model, const FeatureBank& bank,
                              Span<const CandidateSpan> candidates, EffortStandardizer& out);

// The two steps the offline evaluation above and the causal stream segmenter
// (stream_segmenter.h) share, so that both compute the same numbers. Neither allocates.

// Floats of scratch evaluate_shift_rows() needs for `count` vectors (0 for an empty model or
// count < 1; the same for every count >= 1).
std::size_t shift_rows_scratch_size(const EffortModel& model, int count);

// Classifier `shift` on `count` standardised input vectors: vector c is row
// row_index[c * index_stride] of `rows` (row-major, U = model.input_count() floats a row).
// Writes out[c * 12 + 3 * factor + element]. The ensemble's own kernel (a fixed summation order
// and one sigmoid algorithm in every SSE2/AVX2/AVX-512 build), so a vector's outputs depend
// neither on `count` nor on the machine's vector width. kInvalidArgument for a bad shift,
// a row index outside `rows` or a wrong-sized `out`; kBufferTooSmall for short scratch.
Status evaluate_shift_rows(const EffortModel& model, int shift, Span<const float> rows,
                           const std::int32_t* row_index, std::size_t index_stride, int count,
                           Span<float> out, Span<float> scratch);

// Eq. 1-2 for one candidate: `outputs` holds the 12 outputs of each of `shift_count`
// classifiers (shift-major). Writes their mean to `mean12` and returns the deviation
// d = mean over the classifiers of |m - x_k|_1 (0 for shift_count < 1).
float ensemble_deviation(Span<const float> outputs, int shift_count, Span<float> mean12);

// Agreement on the Effort *label* rather than on the raw outputs: for each factor the element
// the mean `mean12` picks (its largest output), and the share of the `shift_count` classifiers
// in `outputs` (shift-major, 12 each) whose own largest output of that factor is the same
// element, averaged over the 4 factors. In [0, 1]; 1 = every classifier names the same
// elements; 0 for shift_count < 1 or short spans. Ties pick the lower element.
float ensemble_label_agreement(Span<const float> outputs, int shift_count, Span<const float> mean12);

}  // namespace labanseg
