// The behaviours JSON (`labanseg behaviours --out`) and picture (`--picture`) of a take.
//
//   {"format": "labanseg-behaviours", "version": 1, "take": "...", "native_fps": 120.0,
//    "native_frames": 4579, "types": 4,
//    "behaviours": [{"start_s": 0.0, "end_s": 4.58, "start_frame": 1, "end_frame": 550, "type": 0,
//                    "type_similarity": 0.83}, ...]}
//
// Frames are native, 1-based and inclusive, as in the segments JSON and the truth CSV.
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/behaviours.h"

namespace labanseg {

std::string behaviours_to_json(const std::string& take_path, const BodyTracks& tracks,
                               const BehaviourSegmentation& result);

// A behaviour on the native timeline (1-based inclusive frames, seconds).
struct NativeBehaviour {
  int start_frame = 0, end_frame = 0;
  double start_s = 0.0, end_s = 0.0;
};
NativeBehaviour native_behaviour(const BodyTracks& tracks, const Behaviour& b);

// The picture: the novelty curve with the boundaries, the behaviours coloured by type and, when
// `truth` is not empty, the truth's spans coloured by label, on one time axis. Throws InputError
// when it cannot be written.
void write_behaviours_png(const std::string& path, const std::string& title, const BodyTracks& tracks,
                          const BehaviourSegmentation& result, const std::vector<TruthSpan>& truth);

}  // namespace labanseg
