#include "labanseg/authoring/effort/effort_corpus.h"

#include <algorithm>
#include <filesystem>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"

namespace labanseg {

bool parse_effort_clip_name(const std::string& stem, std::string& action,
                            int label[kEffortFactorCount], std::string* why) {
  // Split from the right: the action itself may contain underscores.
  std::vector<std::string> parts;
  std::size_t end = stem.size();
  for (int k = 0; k < 4; ++k) {
    const std::size_t us = stem.rfind('_', end == 0 ? 0 : end - 1);
    if (us == std::string::npos || end == 0) {
      if (why) *why = "expected <action>_<space>_<weight>_<time>_<flow>, e.g. Picking_-1_0_1_1";
      return false;
    }
    parts.push_back(stem.substr(us + 1, end - us - 1));
    end = us;
  }
  action = stem.substr(0, end);
  if (action.empty()) {
    if (why) *why = "the action name before the four Effort values is empty";
    return false;
  }
  // parts holds flow, time, weight, space (file order reversed).
  int file_values[4];
  for (int k = 0; k < 4; ++k) {
    const std::string& p = parts[static_cast<std::size_t>(3 - k)];
    if (p == "-1") {
      file_values[k] = -1;
    } else if (p == "0") {
      file_values[k] = 0;
    } else if (p == "1" || p == "+1") {
      file_values[k] = 1;
    } else {
      if (why) *why = "Effort value '" + p + "' is not -1, 0 or 1";
      return false;
    }
  }
  // File order: space, weight, time, flow. Model order: space, time, weight, flow.
  label[static_cast<int>(EffortFactor::kSpace)] = file_values[0] + 1;
  label[static_cast<int>(EffortFactor::kWeight)] = file_values[1] + 1;
  label[static_cast<int>(EffortFactor::kTime)] = file_values[2] + 1;
  label[static_cast<int>(EffortFactor::kFlow)] = file_values[3] + 1;
  return true;
}

double role_path_length(const BodyTracks& tracks, JointRole role) {
  double sum = 0.0;
  for (std::size_t f = 1; f < tracks.body.size(); ++f) {
    sum += length(tracks.body[f][role] - tracks.body[f - 1][role]);
  }
  return sum;
}

Limb acting_arm(const BodyTracks& tracks, double* right_path, double* left_path) {
  const double right = role_path_length(tracks, JointRole::kRightWrist);
  const double left = role_path_length(tracks, JointRole::kLeftWrist);
  if (right_path) *right_path = right;
  if (left_path) *left_path = left;
  return left > right ? Limb::kLeftArm : Limb::kRightArm;
}

EffortClip load_effort_clip(const std::string& path, int min_frames) {
  EffortClip clip;
  clip.path = path;
  clip.name = std::filesystem::path(path).stem().string();
  std::string why;
  if (!parse_effort_clip_name(clip.name, clip.action, clip.label, &why)) {
    throw InputError::in_file(path, why);
  }
  const Take take = load_take(path);
  const RoleMap roles = take_roles(take);
  const BodyTracks tracks = make_body_tracks(take, roles);
  if (tracks.frame_count() < min_frames) {
    throw InputError::in_file(path, "clip has " + std::to_string(tracks.frame_count()) +
                                        " frames at 30 Hz, at least " + std::to_string(min_frames) +
                                        " expected");
  }
  clip.arm = acting_arm(tracks, &clip.right_wrist_path, &clip.left_wrist_path);
  clip.track = limb_track_of(tracks, clip.arm);
  return clip;
}

std::vector<EffortClip> load_effort_corpus(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError::in_file(dir, "not a folder of Effort clips");
  std::vector<std::string> paths;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".bvh") paths.push_back(e.path().string());
  }
  if (ec) throw InputError::in_file(dir, "cannot list the folder: " + ec.message());
  if (paths.empty()) {
    throw InputError::in_file(dir,
                              "no .bvh clips named <action>_<space>_<weight>_<time>_<flow>.bvh");
  }
  std::sort(paths.begin(), paths.end());
  std::vector<EffortClip> clips;
  clips.reserve(paths.size());
  for (const std::string& p : paths) clips.push_back(load_effort_clip(p));
  return clips;
}

std::vector<std::string> effort_actions(const std::vector<EffortClip>& clips,
                                        std::vector<int>* clip_action) {
  std::vector<std::string> actions;
  if (clip_action) clip_action->clear();
  for (const EffortClip& c : clips) {
    auto it = std::find(actions.begin(), actions.end(), c.action);
    const int index = static_cast<int>(it - actions.begin());
    if (it == actions.end()) actions.push_back(c.action);
    if (clip_action) clip_action->push_back(index);
  }
  return actions;
}

}  // namespace labanseg
