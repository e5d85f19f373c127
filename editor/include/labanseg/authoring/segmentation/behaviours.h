// Behaviours: the take's consecutive stretches of one activity (walk, jump, punches), found
// without labels, each with a type so that the second walk of a take gets the first walk's.
// Boundaries are the peaks of the whole-body novelty curve (activity_change.h) over what the
// body repeats (activity descriptors), at a kernel several motions wide; stretches between them
// are grouped into types (type_clustering.h) by how well each one's moments find twins in the
// other, and neighbours of one type are joined.
#pragma once

#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/segmentation/type_clustering.h"

namespace labanseg {

struct Behaviour {
  int start_frame30 = 0;  // 30 Hz frames, inclusive; behaviours cover the take end to end
  int end_frame30 = 0;
  int type = 0;
  double type_similarity = 0.0;  // in [0, 1], to its type's centre
};

// Every default below was chosen by docs/make_behaviours.sh's grid on clip chains: the Bandai
// chains of the quality benchmark, PERFORM run chains, where one action comes back, and Bandai
// style-run chains, where a gesture repeats in other styles and comes back (docs/behaviours.md),
// never on the CMU takes the report gives figures for. `lma` keeps whole behaviours with
// settings of its own (lma_behaviour_options(), lma_segmenter.h).
struct BehaviourOptions {
  int half_width_frames = 45;  // 1.5 s at 30 Hz: the novelty kernel's half-width
  double peak_fraction = 0.3;  // boundaries: novelty peaks at or above this share of the largest
  int min_gap_frames = 120;    // 4 s: the shortest behaviour between two boundaries
  int activity_window_frames = 60;  // 2 s: novelty over activity_descriptors of this window (0 = poses)
  // Two stretches are of one type unless the moments of one lie farther from their nearest
  // moments in the other than this many times a moment's distance to its nearest twin in its own
  // stretch (how closely one activity repeats itself), the median over the take; 0 = the
  // silhouette's cut (clustering.min_silhouette).
  double type_scale = 1.0;
  // When set, a pair's cut is at least type_scale times the tighter of the two stretches' own
  // repetition distances (the median of their moments' nearest twins in their own stretch), so
  // that an activity that repeats itself loosely (punches thrown differently each time) is not
  // held to the take's tightest activities (walks); it only ever raises a pair's cut.
  bool pair_scale_floor = true;
  // Each boundary may move this far (frames; 3 s) to where the frames around it are best told
  // apart by the two behaviours' own moments; 0 = boundaries stay at the novelty peaks.
  int refine_frames = 90;
  TypeClusteringOptions clustering;
};

struct BehaviourSegmentation {
  std::vector<Behaviour> behaviours;
  std::vector<double> novelty;  // per 30 Hz frame (activity_novelty)
  int types = 0;
};

BehaviourSegmentation find_behaviours(const BodyTracks& tracks, const BehaviourOptions& options = {});

}  // namespace labanseg
