// C3D reader: header and parameter section, integer and float storage, Intel/DEC/MIPS
// processor types, point scale, analog samples skipped. Every marker becomes a root joint
// (parent -1) named by its POINT:LABELS entry (trailing spaces stripped, prefixes such as
// "Daniel:" kept), whose local translation is its position in metres (POINT:UNITS mm, cm, m
// or in; mm when absent) turned from the lab frame to Y-up right-handed.
//
// Up axis: POINT:Y_SCREEN when present; else the lab axis along which the head markers sit
// above the ankle markers (sternum / pelvis markers when those are missing); else +Z. The
// rule used is written to Take::notes.
//
// Missing samples (negative residual word, or NaN/infinite coordinates) are gaps. A run of
// at most kMaxFilledGapFrames missing frames with a real sample on both sides is filled by
// linear interpolation (present = 1, Gap::filled = true). Longer runs, and runs touching the
// first or last frame, stay absent (present = 0, Gap::filled = false) and hold the nearest
// real sample, so no NaN reaches the take. Take::present is always filled for C3D.
#pragma once

#include <string>
#include <string_view>

#include "labanseg/authoring/io/take.h"

namespace labanseg {

// Native frames: a gap at or below this length is filled by linear interpolation.
constexpr int kMaxFilledGapFrames = 12;

// Header and parameters that disagree (frame count, marker count, scale, data start, analog
// samples per frame, rate) are settled by the data present, a data section shorter than
// claimed reads its whole frames, and markers without labels are named *N: each is a note in
// Take::notes (the rules are at the top of c3d_loader.cpp).
//
// Parses C3D bytes held in memory; `path` names them in errors. Throws InputError
// "PATH: byte N: ..." for: a file shorter than the header, a wrong key byte, a parameter
// pointer past the end, parameter records running past their section, an unknown processor
// type, no markers or more than 10000, more than 10 million frames, a zero point scale, a data
// start inside the header, a data section without one whole frame (bytes expected vs
// present), bad units, and no usable frame rate in POINT:RATE or the header.
Take parse_c3d(std::string_view bytes, const std::string& path);
// Reads `path` and parses it (InputError also when the file cannot be read).
Take load_c3d(const std::string& path);

}  // namespace labanseg
