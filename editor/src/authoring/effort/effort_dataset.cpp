#include "labanseg/authoring/effort/effort_dataset.h"

#include <cmath>
#include <stdexcept>

#include "labanseg/authoring/effort/effort_parallel.h"
#include "labanseg/runtime/feature_bank.h"

namespace labanseg {

void effort_shifted_window(int frames, int start_shift, int end_shift, int& first, int& last) {
  first = start_shift;
  last = frames - 1 + end_shift;
  if (last - first + 1 >= kEffortMinWindowFrames) return;
  // Widen about the centre (rounded down) to the minimum length.
  const int centre2 = first + last;  // twice the centre
  first = static_cast<int>(std::floor((centre2 - (kEffortMinWindowFrames - 1)) / 2.0));
  last = first + kEffortMinWindowFrames - 1;
}

std::vector<float> clip_features(Span<const LimbFrame> track, int pad, int first, int last) {
  FeatureBank bank;
  const Status prepared = bank.prepare(track, pad);
  if (prepared != Status::kOk) {
    throw std::invalid_argument(std::string("feature bank: ") + status_message(prepared) +
                                " for a track of " + std::to_string(track.size()) + " frames");
  }
  std::vector<float> out(static_cast<std::size_t>(FeatureBank::feature_count()));
  const Status s = bank.evaluate(first, last, Span<float>(out));
  if (s != Status::kOk) {
    throw std::invalid_argument(std::string("feature bank: ") + status_message(s) + " for frames " +
                                std::to_string(first) + ".." + std::to_string(last));
  }
  return out;
}

EffortTrainingSet make_effort_training_set(const std::vector<EffortClip>& clips, int max_shift,
                                           int threads) {
  EffortTrainingSet set;
  std::vector<int> group;
  set.group_names = effort_actions(clips, &group);
  set.group = group;
  set.feature_count = FeatureBank::feature_count();
  set.max_shift = max_shift;
  for (int i = 0; i < set.feature_count; ++i)
    set.feature_names.push_back(FeatureBank::feature_name(i));
  auto banks = std::make_shared<std::vector<FeatureBank>>(clips.size());
  auto frames = std::make_shared<std::vector<int>>();
  for (const EffortClip& c : clips) {
    set.clip_names.push_back(c.name);
    set.arm.push_back(c.arm);
    EffortLabels l;
    for (int f = 0; f < kEffortFactorCount; ++f) l[static_cast<std::size_t>(f)] = c.label[f];
    set.labels.push_back(l);
    frames->push_back(static_cast<int>(c.track.size()));
  }
  run_parallel_jobs(static_cast<int>(clips.size()), threads, [&](int i) {
    const EffortClip& c = clips[static_cast<std::size_t>(i)];
    const Status s =
        (*banks)[static_cast<std::size_t>(i)].prepare(Span<const LimbFrame>(c.track), max_shift);
    if (s != Status::kOk) {
      throw std::invalid_argument(c.path + ": feature bank: " + status_message(s));
    }
  });
  const int count = set.feature_count;
  set.features = [banks, frames, count, max_shift](int i, int j, const std::vector<int>& columns) {
    if (i < -max_shift || i > max_shift || j < -max_shift || j > max_shift) {
      throw std::invalid_argument("shift beyond the prepared padding");
    }
    const Eigen::Index cols = columns.empty() ? count : static_cast<Eigen::Index>(columns.size());
    Eigen::MatrixXd out(static_cast<Eigen::Index>(banks->size()), cols);
    std::vector<float> row(static_cast<std::size_t>(cols));
    for (std::size_t c = 0; c < banks->size(); ++c) {
      int first = 0, last = 0;
      effort_shifted_window((*frames)[c], i, j, first, last);
      const Status s = columns.empty()
                           ? (*banks)[c].evaluate(first, last, Span<float>(row))
                           : (*banks)[c].evaluate_selected(first, last, Span<const int>(columns),
                                                           Span<float>(row));
      if (s != Status::kOk) {
        throw std::invalid_argument(std::string("feature bank: ") + status_message(s) +
                                    " for clip " + std::to_string(c) + " frames " +
                                    std::to_string(first) + ".." + std::to_string(last));
      }
      for (Eigen::Index k = 0; k < cols; ++k) {
        const float v = row[static_cast<std::size_t>(k)];
        if (!std::isfinite(v)) {
          const int feature =
              columns.empty() ? static_cast<int>(k) : columns[static_cast<std::size_t>(k)];
          throw std::invalid_argument("feature bank: non-finite " +
                                      FeatureBank::feature_name(feature) + " for clip " +
                                      std::to_string(c));
        }
        out(static_cast<Eigen::Index>(c), k) = v;
      }
    }
    return out;
  };
  set.unshifted = set.features(0, 0, {});
  return set;
}

}  // namespace labanseg
