// Scoring types against labelled truth (issue 21):
// - behaviours against behaviour truth by Krüger et al.'s (2017) frame accuracy: every labelled
//   frame's type, mapped to a truth label one-to-one by the assignment that agrees on the most
//   frames, against its label. Strict counts every frame; tolerant also counts as right a frame
//   near a truth boundary that carries the label of either side of it ("near": inside the
//   annotator's end window when the truth gives one, else within `tolerance_s`).
// - motion types against motion truth (the clip chains: a clip's label is its motion): purity,
//   the share of segments whose type's most common label is their own.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/behaviours.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

struct FrameAccuracy {
  int frames = 0;       // labelled native frames
  int strict = 0;       // frames whose mapped type is their label
  int tolerant = 0;     // strict, plus frames near a boundary labelled as either side
  int types = 0;        // behaviour types found
  int labels = 0;       // distinct truth labels
  std::vector<std::string> label_of_type;  // per type: its label, empty when mapped to none
  double strict_share() const { return frames > 0 ? double(strict) / frames : 0.0; }
  double tolerant_share() const { return frames > 0 ? double(tolerant) / frames : 0.0; }
};

// `behaviours` in 30 Hz frames of `tracks`; `truth` in native frames (truth_csv.h).
FrameAccuracy behaviour_frame_accuracy(const std::vector<Behaviour>& behaviours, const BodyTracks& tracks,
                                       const std::vector<TruthSpan>& truth, double tolerance_s = 0.5);

struct TypePurity {
  int segments = 0;  // typed segments that overlap a labelled truth span
  int pure = 0;      // of those, the ones whose type's most common label is their own
  int types = 0;     // types among those segments
  int labels = 0;    // distinct labels among them
  double share() const { return segments > 0 ? double(pure) / segments : 0.0; }
};

// Each typed segment (30 Hz) takes the label of the truth span (native frames of `tracks`) it
// overlaps most; segments that overlap none are left out.
TypePurity motion_type_purity(const std::vector<Segment>& segments, const BodyTracks& tracks,
                              const std::vector<TruthSpan>& truth);

}  // namespace labanseg
