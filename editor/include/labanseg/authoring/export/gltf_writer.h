// glTF 2.0 export (DESIGN.md data flow, last arrow): one binary .glb per take holding
//   - the skeleton as a node hierarchy in its rest pose under one "armature" node;
//   - a skin (inverse bind matrices = the inverse rest-pose world transforms) and a skinned
//     mesh with one octahedron along every bone (parent -> child link), fully weighted to the
//     parent joint, so DCCs and engines import an armature rather than empties;
//   - one animation per clip, named after it, time from 0 s, LINEAR samplers for every joint's
//     rotation (unit, sign-continuous quaternions) and the translation of every root (and of any
//     other joint whose translation moves), one key per native frame;
//   - metadata in `extras` (schema: docs/export.md): per animation the source take, frame range,
//     limb, Effort outputs and winning elements, confidence, motion type and variation; on the
//     scene the state machine.
// The CLI (`labanseg export`) and the editor share this writer.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "labanseg/authoring/export/state_machine.h"
#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/segmentation/segments_file.h"

namespace labanseg {

// One clip to export: a span of the take in native frames plus what the segmenter said of it.
struct ExportClip {
  std::string name;     // the glTF animation's name; unique and non-empty
  int start_frame = 0;  // native frames, 1-based, inclusive (as in the segments file)
  int end_frame = 0;    // > start_frame: a clip lasts at least one frame interval
  int segment_id = 0;   // id in the segments file, 0 when the clip has none
  std::string limb;     // "right_arm", "left_arm", "both", "right_leg", "left_leg" or empty
  double confidence = 0.0;
  bool has_effort = false;
  // Factor-major (space, time, weight, flow) x (indulging, neutral, condensing), as Segment.
  std::array<float, 12> effort{};
  int type = -1;       // motion type (Segment::type); -1 = not grouped
  int variation = -1;  // 0-based index among the clips of its type in take order (assign_variations)
};

// Sets every typed clip's `variation` to its rank among the clips of its type by start frame
// (ties: the order given), and -1 for untyped ones.
void assign_variations(std::vector<ExportClip>& clips);

// The clips' types in their order (what group_states_by_type reads).
std::vector<int> clip_types(const std::vector<ExportClip>& clips);

// Throws InputError "SOURCE: message" naming the clip when: there is no clip, a name is empty,
// has a control character or is used twice, a clip starts before frame 1, ends after the
// take's last frame, does not end after it starts, or overlaps another clip by more than the
// one frame where one may end and the next begin. `source` says where the clips came from
// (the segments file for the CLI).
void validate_export_clips(const Take& take, const std::vector<ExportClip>& clips,
                           const std::string& source);

// The whole .glb file in memory. Validates the clips (source "export") and `machine` against
// them first; throws InputError on any problem. Samples in an unfilled gap of the take (C3D)
// hold the joint's last present sample before the gap (its rest pose when there is none).
std::string build_glb(const Take& take, const std::vector<ExportClip>& clips,
                      const StateMachine& machine);

// build_glb, then write_file_atomically(path): on any error nothing is written and an existing
// file at `path` is left as it was.
void write_glb(const std::string& path, const Take& take, const std::vector<ExportClip>& clips,
               const StateMachine& machine);

// ---- From a segments file (labanseg export) -------------------------------------------

// Throws InputError "SEGMENTS_PATH: message" unless the segments file was made for this take:
// same file name (basename of SegmentsFile::take vs Take::source), same native frame count and
// same native rate (within 1e-6 relative).
void check_segments_match_take(const Take& take, const SegmentsFile& segments,
                               const std::string& segments_path);

// Which segments become clips.
struct ClipSelection {
  enum class Mode {
    kAll,             // every segment (they must not overlap)
    kIds,             // the listed ids
    kNonOverlapping,  // most confident first, skipping any that overlaps one already taken
  };
  Mode mode = Mode::kAll;
  std::vector<int> ids;  // kIds: segment ids, each at most once
};
// "all", "non-overlapping" or a comma-separated list of ids ("3,5,7"). Throws InputError
// naming `what` (the option, e.g. "--accept") for anything else, an id below 1 or an id
// listed twice.
ClipSelection parse_clip_selection(const std::string& text, const std::string& what);

// Clip names by segment id from `path`: a JSON object {"3": "wave", ...} or a text file with one
// "ID NAME" per line (NAME is the rest of the line, trimmed; blank lines and lines starting
// with '#' are skipped). Throws InputError "PATH:LINE: message" (text) or "PATH: message"
// (JSON) for a malformed line or entry, an empty name, an id given twice, or over 1,000,000
// entries.
std::map<int, std::string> read_clip_names(const std::string& path);

// "<limb>_<id>" with the id at least two digits ("right_arm_03"); "clip_<id>" without a limb.
std::string default_clip_name(const StoredSegment& segment);

// The clips to export, ordered by start frame: checks the file against the take, picks the
// selected segments (an id not in the file is an error; kNonOverlapping takes segments by
// decreasing confidence, ties to the earlier start, and skips one that shares more than a
// boundary frame with a segment already taken — the per-limb segments of `labanseg segment`
// overlap), names them (`names` by id, else
// default_clip_name; a name for an id not in the file is an error naming `names_path`), keeps
// their motion types (assign_variations numbers the variations) and validates them with
// validate_export_clips(take, clips, segments_path).
std::vector<ExportClip> clips_from_segments(const Take& take, const SegmentsFile& segments,
                                            const std::string& segments_path,
                                            const ClipSelection& selection,
                                            const std::map<int, std::string>& names,
                                            const std::string& names_path);

}  // namespace labanseg
