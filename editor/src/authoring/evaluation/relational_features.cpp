#include "labanseg/authoring/evaluation/relational_features.h"

#include <algorithm>
#include <cmath>

namespace labanseg {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Thresholds (body units, body units per second, degrees).
constexpr float kHandFront = 1.0f;     // wrist ahead of the sternum's frontal plane
constexpr float kHandSideways = 1.0f;  // wrist outward of its shoulder
constexpr float kBentDegrees = 120.f;  // elbow or knee angle below this: bent
constexpr float kFastHand = 3.0f;      // bu/s
constexpr float kHandsApart = 3.0f;
constexpr float kHandsTogether = 0.75f;
constexpr float kBentForward = 0.42f;  // sin(25 deg): pelvis-to-head tilt towards +Z
constexpr float kRootMoving = 1.5f;    // bu/s, horizontal
constexpr float kTurning = 60.f;       // deg/s of the shoulder line's heading
constexpr float kFootRaised = 0.5f;
constexpr float kFootFront = 1.0f;
constexpr float kFootSideways = 0.8f;
constexpr float kFastFoot = 3.0f;
constexpr float kFeetApart = 2.5f;
constexpr float kAirborne = 0.4f;  // lower ankle above the take's ground level

using R = JointRole;

std::vector<RelationalFeature> make_list() {
  std::vector<RelationalFeature> list;
  auto sided = [&](const std::string& what, const std::string& rule, bool legs) {
    for (const char* side : {"right", "left"})
      list.push_back({std::string(side) + "_" + what, rule, legs});
  };
  sided("hand_in_front", "wrist.z > 1.0 bu (ahead of the sternum's frontal plane)", false);
  sided("hand_above_head", "wrist.y > head.y", false);
  sided("hand_above_shoulder", "wrist.y > shoulder.y", false);
  sided("hand_sideways", "wrist 1.0 bu outward of its shoulder (x)", false);
  sided("elbow_bent", "angle shoulder-elbow-wrist < 120 deg", false);
  sided("hand_fast", "world wrist speed > 3 bu/s", false);
  sided("hand_below_hips", "wrist.y < pelvis.y", false);
  list.push_back({"hands_far_apart", "distance(left wrist, right wrist) > 3 bu", false});
  list.push_back({"hands_together", "distance(left wrist, right wrist) < 0.75 bu", false});
  list.push_back({"bent_forward", "pelvis-to-head tilted > 25 deg towards the facing (+z)", false});
  list.push_back({"root_moving", "world pelvis horizontal speed > 1.5 bu/s", false});
  list.push_back({"turning", "world heading of the shoulder line turns > 60 deg/s", false});
  sided("foot_raised", "ankle.y > other ankle.y + 0.5 bu", true);
  sided("knee_bent", "angle hip-knee-ankle < 120 deg", true);
  sided("foot_in_front", "ankle.z > other ankle.z + 1.0 bu", true);
  sided("foot_sideways", "ankle 0.8 bu outward of its hip (x)", true);
  sided("foot_fast", "world ankle speed > 3 bu/s", true);
  sided("foot_above_knee", "ankle.y > other knee.y", true);
  list.push_back({"feet_far_apart", "distance(left ankle, right ankle) > 2.5 bu", true});
  list.push_back({"airborne", "lower world ankle > take's ground (5th percentile) + 0.4 bu", true});
  return list;
}

float dot(Vec3f a, Vec3f b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// Angle at `b` of the chain a-b-c, degrees (180 when degenerate).
float angle_deg(Vec3f a, Vec3f b, Vec3f c) {
  const Vec3f u = a - b, v = c - b;
  const float n = length(u) * length(v);
  if (!(n > 1e-12f)) return 180.f;
  const float cosine = std::clamp(dot(u, v) / n, -1.f, 1.f);
  return static_cast<float>(std::acos(static_cast<double>(cosine)) * 180.0 / kPi);
}

// World speed (body units per second) of role `r` at frame f: central differences, one-sided
// at the ends.
float speed(const BodyTracks& t, int f, R r, float scale, bool horizontal = false) {
  const int n = t.frame_count();
  if (n < 2) return 0.f;
  const int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
  Vec3f d = t.world[static_cast<std::size_t>(b)][r] - t.world[static_cast<std::size_t>(a)][r];
  if (horizontal) d.y = 0.f;
  return length(d) * static_cast<float>(t.fps) / (static_cast<float>(b - a) * scale);
}

double shoulder_heading(const RolePose& w) {
  const Vec3f d = w[R::kLeftShoulder] - w[R::kRightShoulder];
  return std::atan2(static_cast<double>(d.z), static_cast<double>(d.x));
}

}  // namespace

const std::vector<RelationalFeature>& relational_feature_list() {
  static const std::vector<RelationalFeature> list = make_list();
  return list;
}

int relational_feature_count() {
  return static_cast<int>(relational_feature_list().size());
}

std::vector<double> RelationalTracks::mean_over(int start30, int end30) const {
  std::vector<double> mean(static_cast<std::size_t>(feature_count), 0.0);
  const int a = std::max(0, start30), b = std::min(frame_count - 1, end30);
  if (b < a) return mean;
  for (int f = a; f <= b; ++f)
    for (int k = 0; k < feature_count; ++k) mean[static_cast<std::size_t>(k)] += at(f, k);
  for (double& m : mean) m /= (b - a + 1);
  return mean;
}

RelationalTracks relational_tracks(const BodyTracks& tracks) {
  RelationalTracks out;
  out.frame_count = tracks.frame_count();
  out.feature_count = relational_feature_count();
  out.legs = tracks.legs_mapped;
  out.bits.assign(
      static_cast<std::size_t>(out.frame_count) * static_cast<std::size_t>(out.feature_count), 0);
  const float scale = tracks.body_scale_m > 0.f ? tracks.body_scale_m : 1.f;

  // Ground level for "airborne": 5th percentile of the lower ankle's world height.
  float ground = 0.f;
  if (out.legs && out.frame_count > 0) {
    std::vector<float> low;
    low.reserve(static_cast<std::size_t>(out.frame_count));
    for (const RolePose& w : tracks.world)
      low.push_back(std::min(w[R::kLeftAnkle].y, w[R::kRightAnkle].y));
    const std::size_t k = low.size() / 20;
    std::nth_element(low.begin(), low.begin() + static_cast<std::ptrdiff_t>(k), low.end());
    ground = low[k];
  }

  const R wrist[2] = {R::kRightWrist, R::kLeftWrist};
  const R elbow[2] = {R::kRightElbow, R::kLeftElbow};
  const R shoulder[2] = {R::kRightShoulder, R::kLeftShoulder};
  const R ankle[2] = {R::kRightAnkle, R::kLeftAnkle};
  const R knee[2] = {R::kRightKnee, R::kLeftKnee};
  const R hip[2] = {R::kRightHip, R::kLeftHip};
  const float outward[2] = {-1.f, 1.f};  // the body's left is +X

  for (int f = 0; f < out.frame_count; ++f) {
    const RolePose& p = tracks.body[static_cast<std::size_t>(f)];
    const RolePose& w = tracks.world[static_cast<std::size_t>(f)];
    std::uint8_t* bit =
        &out.bits[static_cast<std::size_t>(f) * static_cast<std::size_t>(out.feature_count)];
    int k = 0;
    auto set = [&](bool v) { bit[k++] = v ? 1 : 0; };
    for (int s = 0; s < 2; ++s) set(p[wrist[s]].z > kHandFront);
    for (int s = 0; s < 2; ++s) set(p[wrist[s]].y > p[R::kHead].y);
    for (int s = 0; s < 2; ++s) set(p[wrist[s]].y > p[shoulder[s]].y);
    for (int s = 0; s < 2; ++s)
      set(outward[s] * (p[wrist[s]].x - p[shoulder[s]].x) > kHandSideways);
    for (int s = 0; s < 2; ++s)
      set(angle_deg(p[shoulder[s]], p[elbow[s]], p[wrist[s]]) < kBentDegrees);
    for (int s = 0; s < 2; ++s) set(speed(tracks, f, wrist[s], scale) > kFastHand);
    for (int s = 0; s < 2; ++s) set(p[wrist[s]].y < p[R::kPelvis].y);
    const float hands = length(p[R::kLeftWrist] - p[R::kRightWrist]);
    set(hands > kHandsApart);
    set(hands < kHandsTogether);
    const Vec3f spine = p[R::kHead] - p[R::kPelvis];
    set(length(spine) > 0.f && spine.z / length(spine) > kBentForward);
    set(speed(tracks, f, R::kPelvis, scale, true) > kRootMoving);
    {
      const int n = out.frame_count;
      const int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
      double turn = 0.0;
      if (b > a) {
        turn = std::remainder(shoulder_heading(tracks.world[static_cast<std::size_t>(b)]) -
                                  shoulder_heading(tracks.world[static_cast<std::size_t>(a)]),
                              2.0 * kPi);
        turn = std::abs(turn) * 180.0 / kPi * tracks.fps / (b - a);
      }
      set(turn > kTurning);
    }
    if (!out.legs) continue;  // leg bits stay 0
    for (int s = 0; s < 2; ++s) set(p[ankle[s]].y > p[ankle[1 - s]].y + kFootRaised);
    for (int s = 0; s < 2; ++s) set(angle_deg(p[hip[s]], p[knee[s]], p[ankle[s]]) < kBentDegrees);
    for (int s = 0; s < 2; ++s) set(p[ankle[s]].z > p[ankle[1 - s]].z + kFootFront);
    for (int s = 0; s < 2; ++s) set(outward[s] * (p[ankle[s]].x - p[hip[s]].x) > kFootSideways);
    for (int s = 0; s < 2; ++s) set(speed(tracks, f, ankle[s], scale) > kFastFoot);
    for (int s = 0; s < 2; ++s) set(p[ankle[s]].y > p[knee[1 - s]].y);
    set(length(p[R::kLeftAnkle] - p[R::kRightAnkle]) > kFeetApart);
    set((std::min(w[R::kLeftAnkle].y, w[R::kRightAnkle].y) - ground) / scale > kAirborne);
  }
  return out;
}

}  // namespace labanseg
