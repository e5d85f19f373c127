// Comparing two takes in tests: the largest world-position difference of same-named joints,
// counting a string's occurrences in written text (BVH writer and synthetic take round trips),
// and finding a loader's note.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include "labanseg/authoring/io/take.h"

namespace labanseg::test {

// Largest distance (m) between the world positions of same-named joints of `a` and `b` over
// every frame; fails when a joint of `a` is missing from `b` or the frame counts differ.
inline double max_world_error(const Take& a, const Take& b) {
  REQUIRE(a.frame_count == b.frame_count);
  const WorldTracks wa = forward_kinematics(a);
  const WorldTracks wb = forward_kinematics(b);
  double worst = 0.0;
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const int k = b.skeleton.find(a.skeleton.joints[static_cast<std::size_t>(j)].name);
    REQUIRE_MESSAGE(k >= 0,
                    "joint " << a.skeleton.joints[static_cast<std::size_t>(j)].name << " lost");
    for (int f = 0; f < a.frame_count; ++f) {
      if (!a.is_present(f, j)) continue;
      worst = std::max(worst, (wa.position_at(f, j) - wb.position_at(f, k)).norm());
    }
  }
  return worst;
}

// How many times `what` occurs in `text` (overlapping occurrences count).
inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// True when some note of `take` contains `text`; when none does, the notes are logged.
inline bool has_note(const Take& take, const std::string& text) {
  for (const std::string& n : take.notes) {
    if (n.find(text) != std::string::npos) return true;
  }
  for (const std::string& n : take.notes) MESSAGE("note: " << n);
  return false;
}

}  // namespace labanseg::test
