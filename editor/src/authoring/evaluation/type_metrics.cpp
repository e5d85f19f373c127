#include "labanseg/authoring/evaluation/type_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace labanseg {
namespace {

// The one-to-one map of types to labels (some left unmapped when the counts differ) that
// maximises the summed agreement[type][label]: a dynamic programme over the types with the set
// of labels already taken (exact up to 16 labels; beyond that, greedy).
std::vector<int> best_assignment(const std::vector<std::vector<int>>& agreement, int labels) {
  const int types = static_cast<int>(agreement.size());
  std::vector<int> out(static_cast<std::size_t>(types), -1);
  if (labels > 16) {
    std::vector<bool> used(static_cast<std::size_t>(labels), false);
    for (int t = 0; t < types; ++t) {
      int best = -1;
      for (int l = 0; l < labels; ++l) {
        if (!used[static_cast<std::size_t>(l)] &&
            (best < 0 || agreement[static_cast<std::size_t>(t)][static_cast<std::size_t>(l)] >
                             agreement[static_cast<std::size_t>(t)][static_cast<std::size_t>(best)])) {
          best = l;
        }
      }
      if (best >= 0) used[static_cast<std::size_t>(best)] = true, out[static_cast<std::size_t>(t)] = best;
    }
    return out;
  }
  const int masks = 1 << labels;
  // value[t][mask]: the best agreement of types t.. given the labels in mask are taken.
  std::vector<std::vector<int>> value(static_cast<std::size_t>(types + 1), std::vector<int>(static_cast<std::size_t>(masks), 0));
  for (int t = types - 1; t >= 0; --t) {
    for (int mask = 0; mask < masks; ++mask) {
      int best = value[static_cast<std::size_t>(t + 1)][static_cast<std::size_t>(mask)];  // type t unmapped
      for (int l = 0; l < labels; ++l) {
        if (mask & (1 << l)) continue;
        best = std::max(best, agreement[static_cast<std::size_t>(t)][static_cast<std::size_t>(l)] +
                                  value[static_cast<std::size_t>(t + 1)][static_cast<std::size_t>(mask | (1 << l))]);
      }
      value[static_cast<std::size_t>(t)][static_cast<std::size_t>(mask)] = best;
    }
  }
  int mask = 0;
  for (int t = 0; t < types; ++t) {
    for (int l = 0; l < labels; ++l) {
      if (mask & (1 << l)) continue;
      if (agreement[static_cast<std::size_t>(t)][static_cast<std::size_t>(l)] +
              value[static_cast<std::size_t>(t + 1)][static_cast<std::size_t>(mask | (1 << l))] ==
          value[static_cast<std::size_t>(t)][static_cast<std::size_t>(mask)]) {
        out[static_cast<std::size_t>(t)] = l;
        mask |= 1 << l;
        break;
      }
    }
  }
  return out;
}

}  // namespace

FrameAccuracy behaviour_frame_accuracy(const std::vector<Behaviour>& behaviours, const BodyTracks& tracks,
                                       const std::vector<TruthSpan>& truth, double tolerance_s) {
  FrameAccuracy out;
  if (behaviours.empty() || truth.empty() || !(tracks.native_fps > 0.0)) return out;
  std::map<std::string, int> label_index;
  for (const TruthSpan& s : truth) label_index.emplace(s.label, static_cast<int>(label_index.size()));
  std::vector<std::string> label_names(label_index.size());
  for (const auto& [name, index] : label_index) label_names[static_cast<std::size_t>(index)] = name;
  out.labels = static_cast<int>(label_names.size());
  for (const Behaviour& b : behaviours) out.types = std::max(out.types, b.type + 1);
  // The type at each native frame (through its 30 Hz frame).
  const double to30 = tracks.fps / tracks.native_fps;
  const int last30 = tracks.frame_count() - 1;
  std::vector<int> type_at30(static_cast<std::size_t>(tracks.frame_count()), -1);
  for (const Behaviour& b : behaviours) {
    for (int f = std::max(0, b.start_frame30); f <= std::min(last30, b.end_frame30); ++f) {
      type_at30[static_cast<std::size_t>(f)] = b.type;
    }
  }
  // 30 Hz frame k stands for native frames [k / to30, (k + 1) / to30), as native_behaviour() writes them.
  auto type_at = [&](int native) {
    return type_at30[static_cast<std::size_t>(std::clamp(static_cast<int>(std::floor(native * to30 + 1e-9)), 0, last30))];
  };
  std::vector<std::vector<int>> agreement(static_cast<std::size_t>(out.types),
                                          std::vector<int>(label_names.size(), 0));
  for (const TruthSpan& s : truth) {
    const int l = label_index.at(s.label);
    for (int f = s.start_frame; f <= s.end_frame; ++f) {
      const int t = type_at(f);
      if (t >= 0) ++agreement[static_cast<std::size_t>(t)][static_cast<std::size_t>(l)];
    }
  }
  const std::vector<int> label_of = best_assignment(agreement, out.labels);
  for (int t = 0; t < out.types; ++t) {
    const int l = label_of[static_cast<std::size_t>(t)];
    out.label_of_type.push_back(l >= 0 ? label_names[static_cast<std::size_t>(l)] : std::string());
  }
  // Truth in time order, for the boundary windows between neighbours.
  std::vector<TruthSpan> ordered = truth;
  std::sort(ordered.begin(), ordered.end(),
            [](const TruthSpan& a, const TruthSpan& b) { return a.start_frame < b.start_frame; });
  const int tolerance = static_cast<int>(std::lround(tolerance_s * tracks.native_fps));
  for (std::size_t k = 0; k < ordered.size(); ++k) {
    const TruthSpan& s = ordered[k];
    const int own = label_index.at(s.label);
    for (int f = s.start_frame; f <= s.end_frame; ++f) {
      ++out.frames;
      const int t = type_at(f);
      const int mapped = t >= 0 ? label_of[static_cast<std::size_t>(t)] : -1;
      if (mapped == own) {
        ++out.strict;
        ++out.tolerant;
        continue;
      }
      // Near the boundary with the previous or the next span, either side's label is right.
      auto near = [&](const TruthSpan& before, const TruthSpan& after) {
        const int lo = before.end_window_lo >= 0 ? before.end_window_lo : before.end_frame - tolerance;
        const int hi = before.end_window_hi >= 0 ? before.end_window_hi : after.start_frame + tolerance;
        return f >= lo && f <= std::max(hi, after.start_frame) &&
               (mapped == label_index.at(before.label) || mapped == label_index.at(after.label));
      };
      if ((k > 0 && near(ordered[k - 1], s)) || (k + 1 < ordered.size() && near(s, ordered[k + 1]))) ++out.tolerant;
    }
  }
  return out;
}

TypePurity motion_type_purity(const std::vector<Segment>& segments, const BodyTracks& tracks,
                              const std::vector<TruthSpan>& truth) {
  TypePurity out;
  if (!(tracks.native_fps > 0.0)) return out;
  const double to_native = tracks.native_fps / tracks.fps;
  std::map<int, std::map<std::string, int>> count;  // type -> label -> segments
  for (const Segment& s : segments) {
    if (s.type < 0) continue;
    const double a = s.start_frame30 * to_native, b = s.end_frame30 * to_native;
    double most = 0.0;
    const TruthSpan* best = nullptr;
    for (const TruthSpan& t : truth) {
      const double overlap = std::min(b, double(t.end_frame)) - std::max(a, double(t.start_frame));
      if (overlap > most) most = overlap, best = &t;
    }
    if (best == nullptr) continue;
    ++count[s.type][best->label];
    ++out.segments;
  }
  std::map<std::string, int> labels;
  for (const auto& [type, by_label] : count) {
    int top = 0;
    for (const auto& [label, n] : by_label) top = std::max(top, n), labels[label] += n;
    out.pure += top;
  }
  out.types = static_cast<int>(count.size());
  out.labels = static_cast<int>(labels.size());
  return out;
}

}  // namespace labanseg
