// One long take from isolated clips of one skeleton, with each clip's span as exact
// motion-level truth (`labanseg chain`; issue 5, "more truth on real motion").
//
// Layout of the chained take, in native frames of the first clip's rate:
//   hold_0 | clip_1 | hold_1 | transition_1 | clip_2 | hold_2 | transition_2 | ... | clip_n |
//   hold_n
// - hold_0 repeats clip_1's first pose, hold_i (i >= 1) repeats clip_i's last pose: idle
//   stillness whose length is drawn uniformly in [min_hold_s, max_hold_s] from `seed`.
// - transition_i: `transition_frames` frames easing from clip_i's last pose to clip_(i+1)'s
//   first pose (the end poses themselves are not repeated): every joint's local rotation is
//   slerped and every translation lerped with the smoothstep weight u = 3t^2 - 2t^3,
//   t = k / (transition_frames + 1), k = 1..transition_frames.
// - Root alignment: every clip after the first is moved rigidly about the vertical (Y) axis
//   so that its first frame's root stands where the previous clip's last frame left it
//   (horizontal X, Z; the clip keeps its own height) and faces the same way (heading = the
//   twist about Y of the root's rotation). Every root of a multi-root skeleton gets the same
//   rigid motion, so the pose is unchanged; non-root joints' local transforms are copied as is.
// - Rates: a clip at another rate than the first clip is resampled to it (translations
//   linear, rotations slerp over the clip's duration) unless `resample` is false, when it is
//   an InputError naming the clip.
// Frame count = sum of the (resampled) clip lengths + (n - 1) * transition_frames + sum of
// the n + 1 holds. The same clips, options and seed give the same take, bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/io/truth_csv.h"

namespace labanseg {

struct ClipChainOptions {
  std::uint64_t seed = 1;     // draws the hold lengths
  double transition_s = 0.5;  // seconds of eased transition between two clips (>= 0)
  double min_hold_s = 0.3;    // seconds of idle hold, drawn uniformly in [min, max] (>= 0)
  double max_hold_s = 1.5;
  bool resample = true;  // false: a clip at another rate than the first is an error
};

// Where one clip landed in the chain.
struct ChainedClip {
  std::string source;   // the clip's path (Take::source)
  std::string label;    // its truth label (see clip_label)
  int start_frame = 0;  // native frames of the chain, 0-based, inclusive
  int end_frame = 0;
  int frames = 0;             // its length in the chain (after resampling)
  double source_fps = 0.0;    // its own rate
  double heading_turn = 0.0;  // radians about +Y applied to align it (0 for the first clip)
};

struct ClipChain {
  Take take;  // the chained take (format kBvh, fps of the first clip, skeleton of the first)
  std::vector<ChainedClip> clips;
  std::vector<int> hold_frames;  // n + 1 holds, in layout order
  int transition_frames = 0;     // frames of each of the n - 1 transitions
  // One span per clip: native frames, label, empty arm and annotator (format_truth_csv).
  std::vector<TruthSpan> truth() const;
};

// The label a clip gets in the truth: the first '_'-separated part of its file name (without
// folder and extension) that holds no digit ("perform-effort/Picking_-1_0_1_1.bvh" -> "Picking",
// "bandai1/dataset-1_bow_normal_001.bvh" -> "bow"); the part before the first '_' when every
// part holds a digit ("86_01.bvh" -> "86"), the whole stem when it has no '_'.
std::string clip_label(const std::string& path);

// Chains `clips` (at least one; labels from clip_label(Take::source)). Throws InputError
// naming the clip ("CLIP: skeleton differs from FIRST: ...") when a clip's skeleton differs
// from the first's (joint count, names, parents, rest offsets beyond 1e-6 m, except
// of joints whose translation is animated by position channels in both and of End Sites,
// which keep the first clip's offset), when a clip
// has no frames, or when its rate differs and options.resample is false; InputError for
// options out of range (negative lengths, min_hold_s > max_hold_s, more than 60 s of hold or
// transition, or a chain over 2^24 frames).
ClipChain chain_clips(const std::vector<Take>& clips, const ClipChainOptions& options);

// Loads every path (load_take) and chains them; InputError from the loader as well.
ClipChain chain_clip_files(const std::vector<std::string>& paths, const ClipChainOptions& options);

// `take` resampled to `fps` over its duration (frame k at k / fps seconds; frame count
// floor(duration * fps + 1e-9) + 1): translations linear, rotations slerp between the two
// nearest source frames. Returns the take unchanged when the rates agree within 1e-9.
// Throws InputError for fps outside (0, 1000].
Take resample_take(const Take& take, double fps);

}  // namespace labanseg
