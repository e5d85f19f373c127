// Motion types: the segments of a take grouped by how alike their motion is ("these eight clips
// are the same kick"). A segment's motion is its whole-body pose descriptors (activity_change.h)
// resampled to a fixed number of frames; two segments are as far apart as the dynamic time
// warping of those trajectories says (timing may differ between instances); the types come from
// type_clustering.h, their number from the data.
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
  TypeClusteringOptions clustering;
};

// n x n (row-major) DTW distances between the segments' resampled descriptor trajectories, mean
// per warping step, body units.
std::vector<double> segment_distances(const PoseDescriptors& descriptors, const std::vector<Segment>& segments,
                                      const MotionTypeOptions& options = {});

// Sets every segment's `type` and `type_similarity`; returns the number of types.
int assign_motion_types(const BodyTracks& tracks, std::vector<Segment>& segments,
                        const MotionTypeOptions& options = {});

}  // namespace labanseg
