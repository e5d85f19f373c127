// The segments JSON file (DESIGN.md "Interfaces that must stay stable"): the take, its native
// rate, the method and its parameters, and per segment its start/end in native frames
// (1-based, inclusive, like the ground-truth CSV) and in seconds, confidence, limb, and the
// 12 Effort outputs with the winning element per factor; "type" and "type_similarity" when the
// segments are grouped into motion types (motion_types.h).
//
//   {"format": "labanseg-segments", "version": 1, "take": "...", "native_fps": 120.0,
//    "native_frames": 4579, "classifier_fps": 30.0, "method": "lma", "parameters": {...},
//    "segments": [{"id": 1, "start_frame": 13, "end_frame": 240, "start_s": 0.1, "end_s": 1.99,
//                  "confidence": 0.8, "limb": "right_arm", "type": 0, "type_similarity": 0.9,
//                  "effort": {"space": [0.1, 0.2, 0.7], "time": [...], ...},
//                  "elements": {"space": "Direct", ...}}]}
#pragma once

#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/segmentation/segmentation.h"

namespace labanseg {

// A segment as stored in the file, in the take's native frames.
struct StoredSegment {
  int id = 0;
  int start_frame = 0;  // native, 1-based inclusive
  int end_frame = 0;
  double start_s = 0.0, end_s = 0.0;
  Segment segment;      // 30 Hz frames, limb, confidence, effort
};

struct SegmentsFile {
  std::string take;
  double native_fps = 0.0;
  int native_frames = 0;
  double classifier_fps = 30.0;
  std::string method;
  MethodParams parameters;
  std::vector<StoredSegment> segments;
};

// The element (0 indulging, 1 neutral, 2 condensing) of `factor` whose output is largest in a
// segment with Effort (Segment::has_effort), as the file's "elements" names it.
int winning_element(const Segment& segment, EffortFactor factor);

// Builds the file contents for `segments` (30 Hz) of a take with `tracks`.
SegmentsFile make_segments_file(const std::string& take_path, const BodyTracks& tracks,
                                const std::string& method, const MethodParams& params,
                                const std::vector<Segment>& segments);

std::string segments_to_json(const SegmentsFile& file);
// Writes atomically (temporary file beside it, then rename). Throws InputError on failure.
void write_segments_file(const std::string& path, const SegmentsFile& file);
// Throws InputError ("PATH: ...") for malformed files, naming the field and segment.
SegmentsFile read_segments_file(const std::string& path);

}  // namespace labanseg
