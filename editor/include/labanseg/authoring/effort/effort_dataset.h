// What Effort training reads: every clip's labels and action, and its raw FeatureBank
// features under any boundary shift (paper 4.2; DESIGN.md method step 8).
//
// Shift (i, j) moves a clip's start by i and its end by j 30 Hz frames: clip frames [0, n-1]
// become [i, n-1+j]. Clips are isolated, so a range reaching outside a clip reads held
// first/last poses (FeatureBank pad_frames). The features are a function so that training
// can be tested on synthetic matrices with known answers.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "labanseg/authoring/effort/effort_corpus.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

using EffortLabels = std::array<int, kEffortFactorCount>;  // element index per factor

// Raw features (clips x columns) of every clip under shift (start_shift, end_shift); an empty
// `columns` means every feature. Must be thread-safe (const) and deterministic.
using EffortFeatureFunction =
    std::function<Eigen::MatrixXd(int start_shift, int end_shift, const std::vector<int>& columns)>;

struct EffortTrainingSet {
  std::vector<std::string> clip_names;
  std::vector<EffortLabels> labels;  // per clip
  std::vector<int> group;            // action index per clip
  std::vector<Limb> arm;             // acting arm per clip (may be empty for synthetic sets)
  std::vector<std::string> group_names;
  int feature_count = 0;                   // bank features
  int max_shift = 0;                       // largest |shift| `features` accepts
  std::vector<std::string> feature_names;  // feature_count names (for reports)
  EffortFeatureFunction features;
  Eigen::MatrixXd unshifted;  // features(0, 0, {}), computed once

  int clip_count() const { return static_cast<int>(labels.size()); }
};

// Prepares one FeatureBank per clip (padding `max_shift` frames) over `threads` threads and
// wraps them. The banks are shared by the returned set's feature function.
EffortTrainingSet make_effort_training_set(const std::vector<EffortClip>& clips, int max_shift,
                                           int threads);

// Shortest window a shifted clip is read over, in 30 Hz frames.
constexpr int kEffortMinWindowFrames = 4;

// The frames [first, last] that shift (start_shift, end_shift) reads of a clip of `frames`
// 30 Hz frames: [start_shift, frames - 1 + end_shift]. Some corpus clips are only 9-14 frames
// long (sudden ones), so large inward shifts would leave almost nothing or cross over; such a
// window is widened about its centre to kEffortMinWindowFrames (it stays inside the clip and
// its padding whenever the clip has at least that many frames).
void effort_shifted_window(int frames, int start_shift, int end_shift, int& first, int& last);

// Raw bank features of frames [first, last] of `track` (prepared with `pad` held frames).
std::vector<float> clip_features(Span<const LimbFrame> track, int pad, int first, int last);

}  // namespace labanseg
