// Ground-truth spans: the hand-made (or scripted) motions a segmentation is scored against.
//
// File format (DESIGN.md, "Interfaces that must stay stable"): a CSV whose header names
// either `start_frame,end_frame` (native frames, 1-based, inclusive) or `start_s,end_s`
// (seconds from the take's first frame), plus optional `label`, `annotator`, `arm` and
// `end_window_lo,end_window_hi` (native frames: the annotator's window for the end) columns, in
// any order. Other columns are ignored, names are matched case-insensitively,
// blank lines are skipped, CRLF is accepted. Fields are split on every comma: quoted fields
// are not supported, so a label must not contain a comma.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace labanseg {

struct TruthSpan {
  double start_s = 0.0;  // seconds from the take's first frame (native frame 0 is 0 s)
  double end_s = 0.0;
  int start_frame = 0;  // native frames, 0-based, inclusive
  int end_frame = 0;
  std::string label;      // empty when the file has no label column
  std::string annotator;  // empty when the file has no annotator column
  // Which limb performs the motion: "left", "right", "both" (arms), "left_leg", "right_leg";
  // empty when the file has no arm column.
  std::string arm;
  // The annotator's window for the end (end_window_lo/end_window_hi columns: earliest and latest
  // frame the boundary may lie at), native frames, 0-based; -1 when the file gives none.
  int end_window_lo = -1;
  int end_window_hi = -1;
};

// Parses truth CSV text. `path` names the source in errors; `native_fps` (> 0) converts
// between frames and seconds: with frame columns, start_s = start_frame / native_fps; with
// second columns, start_frame = round(start_s * native_fps). When a header names both,
// frames win. Throws InputError "PATH:LINE: message" for a missing column, a field that is
// not a number (frames must be whole numbers >= 1, seconds finite and >= 0), an end before
// its start, or more than 1,000,000 rows / 1e9 frames; "PATH: message" for a bad fps.
std::vector<TruthSpan> parse_truth_csv(std::string_view text, const std::string& path,
                                       double native_fps);
// Reads and parses a file (at most 64 MiB); InputError when it cannot be read.
std::vector<TruthSpan> read_truth_csv(const std::string& path, double native_fps);

// The text of a truth file: header `start_frame,end_frame,label,arm`, one row per span with
// 1-based inclusive native frames (start_s/end_s and annotator are not written). Throws
// InputError naming `path` when a label or arm contains a comma, quote or line break, or
// when a span has end_frame < start_frame or a negative frame.
std::string format_truth_csv(const std::vector<TruthSpan>& spans,
                             const std::string& path = "truth");
// format_truth_csv written atomically (write_file_atomically).
void write_truth_csv(const std::string& path, const std::vector<TruthSpan>& spans);

}  // namespace labanseg
