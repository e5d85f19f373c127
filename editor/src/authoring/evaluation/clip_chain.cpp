#include "labanseg/authoring/evaluation/clip_chain.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string_view>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {
namespace {

constexpr double kOffsetTolerance = 1e-6;  // metres: rest offsets that still count as equal
constexpr double kMaxPauseSeconds = 60.0;  // cap on a hold or a transition
constexpr long long kMaxChainFrames = 1LL << 24;

// Uniform in [0, 1) from the top 53 bits (our own draw, so the numbers do not depend on the
// standard library's distributions).
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Heading of a rotation: the angle of its twist about +Y (radians).
double heading(const Eigen::Quaterniond& q) {
  if (std::abs(q.w()) < 1e-12 && std::abs(q.y()) < 1e-12) return 0.0;
  return 2.0 * std::atan2(q.y(), q.w());
}

std::string describe_joint(const Skeleton& s, int j) {
  return "joint " + std::to_string(j) + " '" + s.joints[static_cast<std::size_t>(j)].name + "'";
}

// True when the joint's translation is animated (position channels): its rest translation
// is then the capture's rest pose only, and may differ between clips of one skeleton (the
// Bandai-Namco clips' Hips offsets do).
bool animated_translation(const Joint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) {
    return c == Channel::kXposition || c == Channel::kYposition || c == Channel::kZposition;
  });
}

// True for an End Site (named "<parent>_end", no channels, no children): its offset moves nothing but itself, and
// captures of one performer may leave it out (the Bandai-Namco clips' Head_end is 10 cm in
// some files, 0 in others). The chain keeps the first clip's.
bool end_site(const Skeleton& s, int j) {
  const Joint& joint = s.joints[static_cast<std::size_t>(j)];
  const std::string_view suffix = "_end";  // the BVH reader's name for an End Site
  if (!joint.channels.empty() || joint.name.size() <= suffix.size() ||
      joint.name.compare(joint.name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  return std::none_of(s.joints.begin(), s.joints.end(), [j](const Joint& o) { return o.parent == j; });
}

void check_same_skeleton(const Take& first, const Take& clip) {
  const Skeleton& a = first.skeleton;
  const Skeleton& b = clip.skeleton;
  const std::string prefix = "skeleton differs from " + first.source + ": ";
  if (a.joint_count() != b.joint_count())
    throw InputError::in_file(clip.source, prefix + std::to_string(b.joint_count()) +
                                               " joints, expected " +
                                               std::to_string(a.joint_count()));
  for (int j = 0; j < a.joint_count(); ++j) {
    const Joint& ja = a.joints[static_cast<std::size_t>(j)];
    const Joint& jb = b.joints[static_cast<std::size_t>(j)];
    if (ja.name != jb.name)
      throw InputError::in_file(clip.source,
                                prefix + describe_joint(b, j) + ", expected '" + ja.name + "'");
    if (ja.parent != jb.parent)
      throw InputError::in_file(clip.source, prefix + describe_joint(b, j) + " has another parent");
    const bool both_animated =
        (animated_translation(ja) && animated_translation(jb)) || (end_site(a, j) && end_site(b, j));
    if ((!both_animated && (ja.rest_translation - jb.rest_translation).norm() > kOffsetTolerance) ||
        ja.rest_rotation.angularDistance(jb.rest_rotation) > 1e-6)
      throw InputError::in_file(clip.source,
                                prefix + describe_joint(b, j) + " has another rest offset");
  }
}

void check_pause(double seconds, const char* what) {
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > kMaxPauseSeconds)
    throw InputError("clip chain: " + std::string(what) + " must be in [0, 60] s, got " +
                     std::to_string(seconds));
}

double smoothstep(double t) {
  return t * t * (3.0 - 2.0 * t);
}

// Appends `count` frames each equal to `pose` (joint_count transforms).
void append_hold(std::vector<LocalTransform>& out, const LocalTransform* pose, int joints,
                 int count) {
  for (int k = 0; k < count; ++k) out.insert(out.end(), pose, pose + joints);
}

// Appends `count` frames easing from pose `a` to pose `b` (both excluded).
void append_transition(std::vector<LocalTransform>& out, const LocalTransform* a,
                       const LocalTransform* b, int joints, int count) {
  for (int k = 1; k <= count; ++k) {
    const double u = smoothstep(static_cast<double>(k) / (count + 1));
    for (int j = 0; j < joints; ++j) {
      LocalTransform t;
      t.translation = (1.0 - u) * a[j].translation + u * b[j].translation;
      t.rotation = a[j].rotation.slerp(u, b[j].rotation).normalized();
      out.push_back(t);
    }
  }
}

}  // namespace

std::string clip_label(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  std::size_t begin = 0;
  while (begin < stem.size()) {  // the first part without a digit names the motion
    const std::size_t end = std::min(stem.find('_', begin), stem.size());
    const std::string part = stem.substr(begin, end - begin);
    if (!part.empty() && std::none_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return part;
    begin = end + 1;
  }
  const std::size_t cut = stem.find('_');
  return cut == std::string::npos || cut == 0 ? stem : stem.substr(0, cut);
}

std::vector<TruthSpan> ClipChain::truth() const {
  std::vector<TruthSpan> spans;
  for (const ChainedClip& c : clips) {
    TruthSpan s;
    s.start_frame = c.start_frame;
    s.end_frame = c.end_frame;
    s.start_s = c.start_frame / take.fps;
    s.end_s = c.end_frame / take.fps;
    s.label = c.label;
    spans.push_back(s);
  }
  return spans;
}

Take resample_take(const Take& take, double fps) {
  if (!(fps > 0.0 && fps <= 1000.0))
    throw InputError::in_file(take.source,
                              "resample rate must be in (0, 1000] fps, got " + std::to_string(fps));
  if (std::abs(take.fps - fps) < 1e-9 || take.frame_count < 2) {
    Take same = take;
    same.fps = fps;
    return same;
  }
  const int joints = take.skeleton.joint_count();
  const int frames = static_cast<int>(std::floor(take.duration_s() * fps + 1e-9)) + 1;
  Take out = take;
  out.fps = fps;
  out.frame_count = frames;
  out.local.assign(static_cast<std::size_t>(frames) * static_cast<std::size_t>(joints), {});
  out.present.clear();
  out.gaps.clear();
  for (int k = 0; k < frames; ++k) {
    const double source = std::min(k / fps * take.fps, static_cast<double>(take.frame_count - 1));
    const int f0 = std::min(static_cast<int>(std::floor(source)), take.frame_count - 2);
    const double u = source - f0;
    for (int j = 0; j < joints; ++j) {
      const LocalTransform& a = take.local_at(f0, j);
      const LocalTransform& b = take.local_at(f0 + 1, j);
      LocalTransform& t = out.local_at(k, j);
      t.translation = (1.0 - u) * a.translation + u * b.translation;
      t.rotation = a.rotation.slerp(u, b.rotation).normalized();
    }
  }
  out.notes.push_back("resampled from " + std::to_string(take.fps) + " to " + std::to_string(fps) +
                      " fps");
  return out;
}

ClipChain chain_clips(const std::vector<Take>& clips, const ClipChainOptions& options) {
  if (clips.empty()) throw InputError("clip chain: no clips given");
  check_pause(options.transition_s, "transition");
  check_pause(options.min_hold_s, "minimum hold");
  check_pause(options.max_hold_s, "maximum hold");
  if (options.min_hold_s > options.max_hold_s)
    throw InputError("clip chain: minimum hold exceeds maximum hold");

  const Take& first = clips.front();
  const double fps = first.fps;
  const int joints = first.skeleton.joint_count();
  std::vector<Take> parts;
  parts.reserve(clips.size());
  for (const Take& clip : clips) {
    if (clip.frame_count < 1) throw InputError::in_file(clip.source, "clip has no frames");
    if (!clip.present.empty() &&
        std::find(clip.present.begin(), clip.present.end(), 0) != clip.present.end())
      throw InputError::in_file(clip.source, "clip has unfilled gaps; chain needs complete clips");
    check_same_skeleton(first, clip);
    if (std::abs(clip.fps - fps) > 1e-9 && !options.resample)
      throw InputError::in_file(clip.source, "clip is at " + std::to_string(clip.fps) +
                                                 " fps, the first clip at " + std::to_string(fps) +
                                                 " fps");
    parts.push_back(resample_take(clip, fps));
  }

  ClipChain chain;
  chain.transition_frames = static_cast<int>(std::lround(options.transition_s * fps));
  std::mt19937_64 rng(options.seed);
  long long total =
      static_cast<long long>(chain.transition_frames) * static_cast<long long>(parts.size() - 1);
  for (std::size_t i = 0; i <= parts.size(); ++i) {
    const double hold_s =
        options.min_hold_s + (options.max_hold_s - options.min_hold_s) * uniform01(rng);
    chain.hold_frames.push_back(static_cast<int>(std::lround(hold_s * fps)));
    total += chain.hold_frames.back();
  }
  for (const Take& p : parts) total += p.frame_count;
  if (total > kMaxChainFrames)
    throw InputError("clip chain: " + std::to_string(total) + " frames exceed the cap of 2^24");

  std::vector<int> roots;
  for (int j = 0; j < joints; ++j)
    if (first.skeleton.joints[static_cast<std::size_t>(j)].parent < 0) roots.push_back(j);
  const int anchor = roots.front();  // validate_take guarantees joint 0 is a root

  std::vector<LocalTransform>& out = chain.take.local;
  out.reserve(static_cast<std::size_t>(total) * static_cast<std::size_t>(joints));
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Take& part = parts[i];
    double turn = 0.0;
    if (i > 0) {
      // Rigid motion about Y taking this clip's first root frame onto the previous last one.
      const LocalTransform* prev_last = &out[out.size() - static_cast<std::size_t>(joints)];
      const LocalTransform& start = part.local_at(0, anchor);
      turn = heading(prev_last[anchor].rotation) - heading(start.rotation);
      const Eigen::Quaterniond q(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitY()));
      const Eigen::Vector3d pivot = start.translation;
      Eigen::Vector3d shift = prev_last[anchor].translation - pivot;
      shift.y() = 0.0;
      for (int f = 0; f < part.frame_count; ++f) {
        for (int r : roots) {
          LocalTransform& t = part.local_at(f, r);
          t.translation = pivot + shift + q * (t.translation - pivot);
          t.rotation = (q * t.rotation).normalized();
        }
      }
      const std::vector<LocalTransform> last(prev_last, prev_last + joints);
      append_hold(out, last.data(), joints, chain.hold_frames[i]);
      append_transition(out, last.data(), &part.local_at(0, 0), joints, chain.transition_frames);
    } else {
      append_hold(out, &part.local_at(0, 0), joints, chain.hold_frames[0]);
    }
    ChainedClip c;
    c.source = part.source;
    c.label = clip_label(part.source);
    c.start_frame = static_cast<int>(out.size() / static_cast<std::size_t>(joints));
    c.frames = part.frame_count;
    c.end_frame = c.start_frame + part.frame_count - 1;
    c.source_fps = clips[i].fps;
    c.heading_turn = turn;
    chain.clips.push_back(c);
    out.insert(out.end(), part.local.begin(), part.local.end());
  }
  const std::vector<LocalTransform> last(out.end() - joints, out.end());
  append_hold(out, last.data(), joints, chain.hold_frames.back());

  Take& take = chain.take;
  take.source = "chain of " + std::to_string(parts.size()) + " clip(s)";
  take.format = TakeFormat::kBvh;
  take.skeleton = first.skeleton;
  take.fps = fps;
  take.frame_count = static_cast<int>(out.size() / static_cast<std::size_t>(joints));
  validate_take(take);
  return chain;
}

ClipChain chain_clip_files(const std::vector<std::string>& paths, const ClipChainOptions& options) {
  std::vector<Take> clips;
  clips.reserve(paths.size());
  for (const std::string& path : paths) clips.push_back(load_take(path));
  return chain_clips(clips, options);
}

}  // namespace labanseg
