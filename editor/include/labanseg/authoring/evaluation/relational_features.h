// Müller–Röder relational features (Müller, Röder & Clausen, SIGGRAPH 2005; Müller & Röder,
// SCA 2006): boolean, per frame, geometric relations between body points ("right hand above
// head", "left elbow bent", "feet far apart"), the inputs of the downstream classifier of the
// paper's 5.2. Their original 39 features read joints our role map does not have (fingers,
// toes, clavicles); this is the documented subset our role joints support, with thresholds in
// body units (BodyTracks::body_scale_m, ~ one upper-arm length) in place of their humerus
// lengths. The list, with each rule, is relational_feature_list() (`labanseg eval --list-features` prints it).
//
// Frames are BodyTracks' 30 Hz frames. Relations of position use the body frame (sternum at
// the origin, body's left at +X, facing +Z, Y up); relations of speed use world positions
// (central differences, divided by the body scale). Leg features need leg roles; when the take
// maps none they are 0 on every frame (RelationalTracks::legs says so).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"

namespace labanseg {

struct RelationalFeature {
  std::string name;  // e.g. "right_hand_above_head"
  std::string rule;  // the relation, e.g. "wrist.y > head.y (body frame)"
  bool needs_legs = false;
};

// Every feature, in column order (33: 19 arm/torso features, 14 leg features).
const std::vector<RelationalFeature>& relational_feature_list();
int relational_feature_count();

// Per 30 Hz frame bits of every feature.
struct RelationalTracks {
  int frame_count = 0;
  int feature_count = 0;
  bool legs = false;               // the leg features were computed
  std::vector<std::uint8_t> bits;  // frame-major: bits[frame * feature_count + k], 0 or 1

  std::uint8_t at(int frame, int feature) const {
    return bits[static_cast<std::size_t>(frame) * static_cast<std::size_t>(feature_count) +
                static_cast<std::size_t>(feature)];
  }
  // The share of frames [start30, end30] (inclusive, clamped to the take) on which each
  // feature holds: one value in [0, 1] per feature. All zeros for an empty range.
  std::vector<double> mean_over(int start30, int end30) const;
};

// The features of every frame of `tracks`. Never fails (frames whose roles are not valid give
// the relation of whatever positions the tracks hold).
RelationalTracks relational_tracks(const BodyTracks& tracks);

}  // namespace labanseg
