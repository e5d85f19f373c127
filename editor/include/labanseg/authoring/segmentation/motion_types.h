// Motion types: the segments of a take grouped by how alike their motion is ("these eight clips
// are the same kick"). A segment's motion is its whole-body pose trajectory (the positions of
// pose_descriptors(), activity_change.h: its speed is the instance's Effort, not its type)
// resampled to a fixed number of frames; two segments are as far apart as the dynamic time
// warping of those trajectories says (timing may differ between instances); the types come from
// type_clustering.h, their number from the data (a distance cut in body units).
#pragma once

#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/segmentation/activity_change.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/authoring/segmentation/type_clustering.h"

namespace labanseg {

struct MotionTypeOptions {
  int samples = 16;  // frames each segment is resampled to
  int band = 4;      // DTW: the most samples one trajectory may run ahead of the other
  // Segments are one type while their types' average DTW distance stays below this, body units
  // (pose_descriptors() are body-scale normalised, so one value serves every skeleton). 1.0 is
  // the largest value that keeps the Bandai chains' clips >= 90 % pure (docs/behaviours.md has
  // the trade-off against the type count on the PERFORM chains).
  double same_type_below = 1.0;
  TypeClusteringOptions clustering;
};

// n x n (row-major) DTW distances between the segments' resampled pose trajectories, mean per
// warping step, body units.
std::vector<double> segment_distances(const PoseDescriptors& descriptors, const std::vector<Segment>& segments,
                                      const MotionTypeOptions& options = {});

// Sets every segment's `type` and `type_similarity`; returns the number of types.
int assign_motion_types(const BodyTracks& tracks, std::vector<Segment>& segments,
                        const MotionTypeOptions& options = {});

}  // namespace labanseg
