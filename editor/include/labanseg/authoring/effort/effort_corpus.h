// The Effort training corpus (paper 4.1; DESIGN.md method steps 6-7): labelled clips, each
// reduced to the track of the arm that performs the action, at 30 Hz in the body frame.
//
// Clip files are named <action>_<space>_<weight>_<time>_<flow>.bvh with each value in
// {-1, 0, +1} (data/README.md): -1 the indulging element (Indirect, Light, Sustained, Free),
// +1 the condensing element (Direct, Strong, Sudden, Bound), 0 neutral. Labels are stored as
// element indices 0 (indulging), 1 (neutral), 2 (condensing) in the paper's factor order
// Space, Time, Weight, Flow (EffortFactor) — note the file order differs (Time third).
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/limb.h"

namespace labanseg {

struct EffortClip {
  std::string path;    // the clip file
  std::string name;    // file name without extension, e.g. "Picking_-1_-1_-1_0"
  std::string action;  // e.g. "Picking"
  int label[kEffortFactorCount] = {1, 1, 1, 1};  // element index per factor (Space, Time, ...)
  // The acting arm (whose wrist path in the body frame is longest over the clip) and both
  // path lengths, body-scale units.
  Limb arm = Limb::kRightArm;
  double right_wrist_path = 0.0;
  double left_wrist_path = 0.0;
  // The acting arm's view of every 30 Hz frame, presented as a right arm (limb.h mirrors a
  // left one), ready for FeatureBank::prepare.
  std::vector<LimbFrame> track;
};

// Parses a clip name (a file stem) into its action and labels. Returns false, with `why` set,
// when the name does not follow <action>_<space>_<weight>_<time>_<flow> with values in
// {-1, 0, 1}.
bool parse_effort_clip_name(const std::string& stem, std::string& action,
                            int label[kEffortFactorCount], std::string* why = nullptr);

// Length of a role's path over the 30 Hz body-frame poses (sum of frame-to-frame steps).
double role_path_length(const BodyTracks& tracks, JointRole role);

// The arm that performs the action: the one whose wrist travels farther in the body frame
// (right on a tie). Fills the two path lengths when the pointers are given.
Limb acting_arm(const BodyTracks& tracks, double* right_path = nullptr,
                double* left_path = nullptr);

// Loads one clip: load_take + take_roles + make_body_tracks + the acting arm's limb_track.
// Labels come from the file name; throws InputError ("PATH: ...") for a name that does not
// parse, a take that does not load, or a clip shorter than `min_frames` 30 Hz frames.
EffortClip load_effort_clip(const std::string& path, int min_frames = 8);

// Every *.bvh clip of `dir`, sorted by file name. Throws InputError when the folder does not
// exist, holds no clip, or a clip fails to load.
std::vector<EffortClip> load_effort_corpus(const std::string& dir);

// The distinct actions of `clips` in first-seen order, and each clip's action index.
std::vector<std::string> effort_actions(const std::vector<EffortClip>& clips,
                                        std::vector<int>* clip_action = nullptr);

}  // namespace labanseg
