#include "labanseg/authoring/evaluation/synthetic_take.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "labanseg/authoring/io/bvh_writer.h"

namespace labanseg {
namespace {

// [SECTION] Skeleton ---------------------------------------------------------------------------

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

constexpr double kPi = 3.14159265358979323846;
constexpr double deg(double degrees) {
  return degrees * kPi / 180.0;
}

struct JointSpec {
  const char* name;
  int parent;
  double x, y, z;  // rest offset from the parent, metres
};

// T-pose, facing +Z, left at +X. Hips 1.00 m above the floor with straight legs; top of the
// head (Head_end) at 1.80 m in this pose, 1.75 m standing (knees slightly bent, see kStandY).
// clang-format off
enum JointIndex {
  kHips, kSpine, kSpine1, kSpine2, kNeck, kHead, kHeadEnd,
  kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand, kLeftHandEnd,
  kRightShoulder, kRightArm, kRightForeArm, kRightHand, kRightHandEnd,
  kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase, kLeftToeEnd,
  kRightUpLeg, kRightLeg, kRightFoot, kRightToeBase, kRightToeEnd,
  kJointCount
};
constexpr double kUpperArm = 0.29, kForearm = 0.25, kThigh = 0.44, kShin = 0.42;
const JointSpec kJoints[kJointCount] = {
    {"Hips", -1, 0.0, 1.0, 0.0},
    {"Spine", kHips, 0.0, 0.10, 0.0},
    {"Spine1", kSpine, 0.0, 0.12, 0.0},
    {"Spine2", kSpine1, 0.0, 0.12, 0.0},
    {"Neck", kSpine2, 0.0, 0.12, 0.0},
    {"Head", kNeck, 0.0, 0.10, 0.0},
    {"Head_end", kHead, 0.0, 0.19, 0.0},
    {"LeftShoulder", kSpine2, 0.03, 0.08, 0.0},
    {"LeftArm", kLeftShoulder, 0.15, 0.01, 0.0},
    {"LeftForeArm", kLeftArm, kUpperArm, 0.0, 0.0},
    {"LeftHand", kLeftForeArm, kForearm, 0.0, 0.0},
    {"LeftHand_end", kLeftHand, 0.18, 0.0, 0.0},
    {"RightShoulder", kSpine2, -0.03, 0.08, 0.0},
    {"RightArm", kRightShoulder, -0.15, 0.01, 0.0},
    {"RightForeArm", kRightArm, -kUpperArm, 0.0, 0.0},
    {"RightHand", kRightForeArm, -kForearm, 0.0, 0.0},
    {"RightHand_end", kRightHand, -0.18, 0.0, 0.0},
    {"LeftUpLeg", kHips, 0.09, -0.06, 0.0},
    {"LeftLeg", kLeftUpLeg, 0.0, -kThigh, 0.0},
    {"LeftFoot", kLeftLeg, 0.0, -kShin, 0.0},
    {"LeftToeBase", kLeftFoot, 0.0, -0.06, 0.13},
    {"LeftToeBase_end", kLeftToeBase, 0.0, 0.0, 0.07},
    {"RightUpLeg", kHips, -0.09, -0.06, 0.0},
    {"RightLeg", kRightUpLeg, 0.0, -kThigh, 0.0},
    {"RightFoot", kRightLeg, 0.0, -kShin, 0.0},
    {"RightToeBase", kRightFoot, 0.0, -0.06, 0.13},
    {"RightToeBase_end", kRightToeBase, 0.0, 0.0, 0.07},
};
// clang-format on

// Per side (0 left, 1 right): joints of the arm and the leg, and the sign of X on that side.
constexpr int kClavicle[2] = {kLeftShoulder, kRightShoulder};
constexpr int kUpperArmJoint[2] = {kLeftArm, kRightArm};
constexpr int kForearmJoint[2] = {kLeftForeArm, kRightForeArm};
constexpr int kWrist[2] = {kLeftHand, kRightHand};
constexpr int kThighJoint[2] = {kLeftUpLeg, kRightUpLeg};
constexpr int kShinJoint[2] = {kLeftLeg, kRightLeg};
constexpr int kAnkle[2] = {kLeftFoot, kRightFoot};
constexpr double side_sign(int side) {
  return side == 0 ? 1.0 : -1.0;
}

// Standing: hips lowered 5 mm from the T-pose so the knees are slightly bent (the leg IK
// stays away from full extension); with the neck and head slightly flexed (Poser::trunk) the
// top of the head is then at 1.745 m.
constexpr double kStandY = 0.995;
const Vec3 kAnkleRest[2] = {Vec3(0.09, 0.08, 0.0), Vec3(-0.09, 0.08, 0.0)};
const Vec3 kWristRest[2] = {Vec3(0.215, 0.905, 0.05), Vec3(-0.215, 0.905, 0.05)};

Vec3 offset(int joint) {
  const JointSpec& j = kJoints[joint];
  return Vec3(j.x, j.y, j.z);
}

// [SECTION] Random numbers (exactly reproducible: no std:: distributions) ---------------------

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    const double unit = static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * unit;
  }
  // Integer in [0, n).
  std::size_t index(std::size_t n) {
    return static_cast<std::size_t>(uniform(0.0, static_cast<double>(n))) % n;
  }

 private:
  std::mt19937_64 engine_;  // its output sequence is fixed by the standard
};

// [SECTION] Script -----------------------------------------------------------------------------

// A body pose the script moves through. World frame; angles in radians.
struct Pose {
  Vec3 wrist[2] = {kWristRest[0], kWristRest[1]};  // wrist (LeftHand/RightHand) targets
  Vec3 ankle[2] = {kAnkleRest[0], kAnkleRest[1]};  // ankle (LeftFoot/RightFoot) targets
  double foot_pitch[2] = {0.0, 0.0};               // toes down > 0
  double trunk_bend = 0.0;                         // forward > 0, spread over three spine joints
  double trunk_twist = 0.0;                        // about +Y; > 0 turns the left shoulder back
  double pelvis_pitch = 0.0;                       // forward > 0
  Vec3 pelvis_shift = Vec3::Zero();                // metres from standing
};

struct Phase {
  double duration_s = 0.0;
  Pose to;
  std::vector<Vec3> via[2];  // wrist via points between the previous key and `to`
};

struct Motion {
  const char* label = "";
  const char* limb = "";
  bool arm_active[2] = {false, false};  // an inactive arm hangs from the moving trunk
  std::vector<Phase> phases;
  int start_frame = 0;  // native frames, set when the timeline is laid out
  int end_frame = 0;
};

enum class Effort { kSudden, kNeutral, kSustained };

double tempo(Rng& rng, Effort effort) {
  switch (effort) {
    case Effort::kSudden:
      return rng.uniform(0.70, 0.85);
    case Effort::kNeutral:
      return rng.uniform(0.90, 1.10);
    case Effort::kSustained:
      return rng.uniform(1.15, 1.35);
  }
  return 1.0;
}

Vec3 jitter(Rng& rng, double amount) {
  const double x = rng.uniform(-amount, amount);
  const double y = rng.uniform(-amount, amount);
  const double z = rng.uniform(-amount, amount);
  return Vec3(x, y, z);
}

// Which arms a motion uses: 0 left, 1 right, 2 both.
enum ArmChoice { kLeft = 0, kRight = 1, kBoth = 2 };
const char* arm_name(ArmChoice a) {
  return a == kLeft ? "left" : a == kRight ? "right" : "both";
}

struct MotionBuilder {
  Motion motion;
  Pose pose;  // the key being edited (starts at rest)

  MotionBuilder(const char* label, ArmChoice arms) {
    motion.label = label;
    motion.limb = arm_name(arms);
    motion.arm_active[0] = arms != kRight;
    motion.arm_active[1] = arms != kLeft;
  }
  bool uses(int side) const { return motion.arm_active[side]; }
  // Sets the wrist target of every arm in use: `left` is given for the left side and
  // mirrored (x negated) for the right.
  void wrists(const Vec3& left) {
    for (int s = 0; s < 2; ++s) {
      if (uses(s)) pose.wrist[s] = Vec3(side_sign(s) * left.x(), left.y(), left.z());
    }
  }
  void key(double duration_s, std::vector<Vec3> via_left = {}) {
    Phase p;
    p.duration_s = duration_s;
    p.to = pose;
    for (int s = 0; s < 2; ++s) {
      if (!uses(s)) continue;
      for (const Vec3& v : via_left) p.via[s].push_back(Vec3(side_sign(s) * v.x(), v.y(), v.z()));
    }
    motion.phases.push_back(std::move(p));
  }
  void rest(double duration_s) {
    pose = Pose();
    key(duration_s);
  }
  // Single-arm trunk twist that brings the working shoulder forward by `degrees`.
  double twist_forward(double degrees) const {
    if (uses(0) && uses(1)) return 0.0;
    return uses(0) ? -deg(degrees) : deg(degrees);
  }
  Motion done(Rng& rng, Effort effort) {
    const double t = tempo(rng, effort);
    double total = 0.0;
    for (const Phase& p : motion.phases) total += p.duration_s * t;
    // Keep every motion 0.8-2.5 s long whatever the tempo.
    const double clamped = std::clamp(total, 0.8, 2.5);
    for (Phase& p : motion.phases) p.duration_s *= t * clamped / total;
    return motion;
  }
};

Motion reach(Rng& rng, ArmChoice arm, Effort effort) {
  MotionBuilder b("reach", arm);
  if (arm == kBoth) {  // overhead
    b.wrists(Vec3(0.22, 1.84, 0.12) + jitter(rng, 0.02));
    b.pose.trunk_bend = deg(-3);
    b.key(0.85);
    b.key(0.15);
    b.rest(0.8);
  } else {
    // (One draw per statement: the order of evaluation of arguments is unspecified.)
    const double x = rng.uniform(0.18, 0.32);
    const double y = rng.uniform(1.25, 1.42);
    const double z = rng.uniform(0.42, 0.47);
    b.wrists(Vec3(x, y, z));
    b.pose.trunk_bend = deg(6);
    b.pose.trunk_twist = b.twist_forward(6);
    b.key(0.75);
    b.key(0.15);
    b.rest(0.7);
  }
  return b.done(rng, effort);
}

Motion punch(Rng& rng, ArmChoice arm) {
  MotionBuilder b("punch", arm);
  b.wrists(Vec3(0.14, 1.30, 0.20));  // guard
  b.key(0.28);
  b.wrists(Vec3(0.03, 1.40, 0.48) + jitter(rng, 0.02));
  b.pose.trunk_twist = b.twist_forward(12);
  b.key(0.16);
  b.wrists(Vec3(0.14, 1.30, 0.20));
  b.pose.trunk_twist = 0.0;
  b.key(0.22);
  b.rest(0.34);
  return b.done(rng, Effort::kSudden);
}

Motion wave(Rng& rng, ArmChoice arm) {
  MotionBuilder b("wave", arm);
  const Vec3 up = Vec3(0.33, 1.62, 0.10) + jitter(rng, 0.02);
  b.wrists(up);
  b.key(0.5);
  const int strokes = 3 + static_cast<int>(rng.index(2));  // 3 or 4 half-cycles
  for (int k = 0; k < strokes; ++k) {
    b.wrists(up + Vec3(k % 2 == 0 ? 0.08 : -0.06, 0.0, 0.0));
    b.key(0.24);
  }
  b.rest(0.55);
  return b.done(rng, Effort::kNeutral);
}

Motion throw_ball(Rng& rng, ArmChoice arm) {
  MotionBuilder b("throw", arm);
  if (arm == kBoth) {  // two-handed overhead throw
    b.wrists(Vec3(0.12, 1.74, -0.12));
    b.pose.trunk_bend = deg(-8);
    b.key(0.6);
    b.wrists(Vec3(0.12, 1.45, 0.46) + jitter(rng, 0.02));
    b.pose.trunk_bend = deg(12);
    b.key(0.3, {Vec3(0.12, 1.76, 0.14)});
  } else {
    b.wrists(Vec3(0.30, 1.60, -0.24));  // wind-up behind the shoulder
    b.pose.trunk_twist = b.twist_forward(-20);
    b.pose.trunk_bend = deg(-5);
    b.key(0.55);
    b.wrists(Vec3(-0.04, 1.06, 0.30) + jitter(rng, 0.02));  // follow-through
    b.pose.trunk_twist = b.twist_forward(20);
    b.pose.trunk_bend = deg(15);
    b.key(0.34, {Vec3(0.26, 1.72, 0.02), Vec3(0.12, 1.52, 0.40)});
  }
  b.rest(0.65);
  return b.done(rng, Effort::kSudden);
}

Motion press(Rng& rng, ArmChoice arm) {
  MotionBuilder b("press", arm);
  b.wrists(Vec3(0.17, 1.25, 0.15));
  b.key(0.55);
  b.wrists(Vec3(0.16, 1.32, 0.46) + jitter(rng, 0.015));
  b.pose.trunk_bend = deg(5);
  b.pose.trunk_twist = b.twist_forward(5);
  b.key(1.1);
  b.rest(0.6);
  return b.done(rng, Effort::kSustained);
}

Motion point(Rng& rng, ArmChoice arm, Effort effort) {
  MotionBuilder b("point", arm);
  const Vec3 at = Vec3(0.36, 1.48, 0.40) + jitter(rng, 0.03);
  b.wrists(at);
  b.pose.trunk_twist = b.twist_forward(4);
  b.key(0.45);
  b.wrists(at + Vec3(0.0, 0.01, 0.015));  // holds, drifting a little
  b.key(0.3);
  b.rest(0.6);
  return b.done(rng, effort);
}

Motion pick_up(Rng& rng, ArmChoice arm) {
  MotionBuilder b("pick_up", arm);
  const double x = arm == kBoth ? 0.13 : 0.16;
  // From a low box: knees bend, hips go back, the trunk leans 75 degrees forward.
  b.wrists(Vec3(x, 0.58, 0.42) + jitter(rng, 0.02));
  b.pose.trunk_bend = deg(45);
  b.pose.pelvis_pitch = deg(30);
  b.pose.pelvis_shift = Vec3(0.0, -0.22, -0.07);
  b.key(0.8, {Vec3(x + 0.03, 0.84, 0.20)});  // forward first: the shoulder goes down and ahead
  b.key(0.15);                               // grasp
  b.wrists(Vec3(x, 1.05, 0.30));             // lifted to the waist, trunk upright again
  b.pose.trunk_bend = 0.0;
  b.pose.pelvis_pitch = 0.0;
  b.pose.pelvis_shift = Vec3::Zero();
  b.key(0.7);
  b.rest(0.5);
  return b.done(rng, Effort::kNeutral);
}

// A front kick with leg `side`; both arms rise to a guard.
Motion kick(Rng& rng, int side) {
  MotionBuilder b("kick", kBoth);
  b.motion.limb = side == 0 ? "left_leg" : "right_leg";
  const double s = side_sign(side);
  b.wrists(Vec3(0.17, 1.22, 0.16));
  b.pose.pelvis_shift = Vec3(-s * 0.04, -0.01, 0.0);  // weight over the standing leg
  b.key(0.3);
  const Pose chamber = [&] {
    Pose p = b.pose;
    p.ankle[side] = Vec3(s * 0.09, 0.42, 0.22);
    p.foot_pitch[side] = 0.4;
    return p;
  }();
  b.pose = chamber;
  b.key(0.28);
  b.pose.ankle[side] = Vec3(s * 0.08, 0.78, 0.66) + jitter(rng, 0.03);
  b.pose.foot_pitch[side] = 0.8;
  b.pose.trunk_bend = deg(-10);
  b.key(0.18);
  b.pose = chamber;
  b.key(0.24);
  b.rest(0.4);
  return b.done(rng, Effort::kSudden);
}

std::vector<Motion> catalogue(Rng& rng) {
  std::vector<Motion> m;
  m.push_back(reach(rng, kLeft, Effort::kNeutral));
  m.push_back(reach(rng, kRight, Effort::kSustained));
  m.push_back(reach(rng, kBoth, Effort::kSustained));
  m.push_back(punch(rng, kRight));
  m.push_back(punch(rng, kLeft));
  m.push_back(punch(rng, kRight));
  m.push_back(punch(rng, kLeft));
  m.push_back(wave(rng, kRight));
  m.push_back(wave(rng, kLeft));
  m.push_back(throw_ball(rng, kRight));
  m.push_back(throw_ball(rng, kLeft));
  m.push_back(throw_ball(rng, kBoth));
  m.push_back(press(rng, kLeft));
  m.push_back(press(rng, kRight));
  m.push_back(press(rng, kBoth));
  m.push_back(point(rng, kRight, Effort::kSudden));
  m.push_back(point(rng, kLeft, Effort::kNeutral));
  m.push_back(pick_up(rng, kRight));
  m.push_back(pick_up(rng, kBoth));
  m.push_back(pick_up(rng, kLeft));
  m.push_back(kick(rng, 1));
  m.push_back(kick(rng, 0));
  // Fisher-Yates with our own generator (std::shuffle's algorithm is unspecified).
  for (std::size_t i = m.size() - 1; i > 0; --i) std::swap(m[i], m[rng.index(i + 1)]);
  return m;
}

// [SECTION] Interpolation ----------------------------------------------------------------------

// Minimum-jerk progress for normalised time u in [0, 1].
double minimum_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// C1 Hermite spline through `points` with chord-length knots (Catmull-Rom tangents), at s in
// [0, 1]; a straight line for two points.
Vec3 spline(const std::vector<Vec3>& points, double s) {
  const std::size_t n = points.size();
  if (n == 2) return points[0] + s * (points[1] - points[0]);
  std::vector<double> knot(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) knot[i] = knot[i - 1] + (points[i] - points[i - 1]).norm();
  const double length = knot[n - 1];
  if (length <= 0.0) return points[0];
  for (double& k : knot) k /= length;
  auto tangent = [&](std::size_t i) -> Vec3 {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == n ? n - 1 : i + 1;
    return (points[b] - points[a]) / (knot[b] - knot[a]);
  };
  std::size_t i = 0;
  while (i + 2 < n && s > knot[i + 1]) ++i;
  const double h = knot[i + 1] - knot[i];
  const double u = h > 0.0 ? (s - knot[i]) / h : 0.0;
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * points[i] + (u3 - 2 * u2 + u) * h * tangent(i) +
         (-2 * u3 + 3 * u2) * points[i + 1] + (u3 - u2) * h * tangent(i + 1);
}

Pose blend(const Pose& from, const Phase& phase, double s) {
  const Pose& to = phase.to;
  Pose p;
  for (int side = 0; side < 2; ++side) {
    std::vector<Vec3> points;
    points.push_back(from.wrist[side]);
    points.insert(points.end(), phase.via[side].begin(), phase.via[side].end());
    points.push_back(to.wrist[side]);
    p.wrist[side] = spline(points, s);
    p.ankle[side] = from.ankle[side] + s * (to.ankle[side] - from.ankle[side]);
    p.foot_pitch[side] = from.foot_pitch[side] + s * (to.foot_pitch[side] - from.foot_pitch[side]);
  }
  p.trunk_bend = from.trunk_bend + s * (to.trunk_bend - from.trunk_bend);
  p.trunk_twist = from.trunk_twist + s * (to.trunk_twist - from.trunk_twist);
  p.pelvis_pitch = from.pelvis_pitch + s * (to.pelvis_pitch - from.pelvis_pitch);
  p.pelvis_shift = from.pelvis_shift + s * (to.pelvis_shift - from.pelvis_shift);
  return p;
}

// The scripted pose of `motion` at `t_s` seconds after its start.
Pose motion_pose(const Motion& motion, double t_s) {
  Pose from;
  double begin = 0.0;
  for (const Phase& phase : motion.phases) {
    if (t_s <= begin + phase.duration_s) {
      return blend(from, phase, minimum_jerk((t_s - begin) / phase.duration_s));
    }
    begin += phase.duration_s;
    from = phase.to;
  }
  return from;
}

// [SECTION] Idle sway --------------------------------------------------------------------------

// A sum of two sines: amplitude a1 at f1 Hz plus a2 at f2 Hz, random phases.
struct Wobble {
  double a1 = 0, f1 = 0, p1 = 0, a2 = 0, f2 = 0, p2 = 0;
  double at(double t) const {
    return a1 * std::sin(2 * kPi * f1 * t + p1) + a2 * std::sin(2 * kPi * f2 * t + p2);
  }
};

struct Idle {
  Wobble root[3], pelvis_yaw, pelvis_roll, breath, head_yaw, head_pitch, wrist[2][3];

  explicit Idle(Rng& rng) {
    auto make = [&](double a1, double f1, double a2, double f2) {
      Wobble w;
      w.a1 = a1;
      w.f1 = f1 * rng.uniform(0.9, 1.1);
      w.p1 = rng.uniform(0.0, 2 * kPi);
      w.a2 = a2;
      w.f2 = f2 * rng.uniform(0.9, 1.1);
      w.p2 = rng.uniform(0.0, 2 * kPi);
      return w;
    };
    root[0] = make(0.004, 0.21, 0.0015, 0.57);
    root[1] = make(0.001, 0.26, 0.0005, 0.71);
    root[2] = make(0.003, 0.16, 0.0010, 0.49);
    pelvis_yaw = make(deg(0.6), 0.11, deg(0.2), 0.43);
    pelvis_roll = make(deg(0.4), 0.19, deg(0.15), 0.61);
    breath = make(deg(0.5), 0.26, deg(0.1), 0.83);
    head_yaw = make(deg(1.5), 0.09, deg(0.5), 0.31);
    head_pitch = make(deg(1.0), 0.14, deg(0.3), 0.52);
    for (auto& side : wrist) {
      for (Wobble& w : side) {
        const double f1 = rng.uniform(0.25, 0.45);
        const double f2 = rng.uniform(0.6, 0.9);
        w = make(0.004, f1, 0.0015, f2);
      }
    }
  }
};

// [SECTION] Posing -----------------------------------------------------------------------------

struct Frame {
  Vec3 position;
  Quat rotation;
};

Frame compose(const Frame& parent, const Vec3& translation, const Quat& rotation) {
  return Frame{parent.position + parent.rotation * translation,
               (parent.rotation * rotation).normalized()};
}

Quat about_x(double a) {
  return Quat(Eigen::AngleAxisd(a, Vec3::UnitX()));
}
Quat about_y(double a) {
  return Quat(Eigen::AngleAxisd(a, Vec3::UnitY()));
}
Quat about_z(double a) {
  return Quat(Eigen::AngleAxisd(a, Vec3::UnitZ()));
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

struct TwoBone {
  Quat upper;  // world rotations
  Quat lower;
};

// Analytic two-bone IK. Both bones point along `axis` (unit, local) in the rest pose and the
// lower bone bends towards `bend` (unit, local, perpendicular to axis). The middle joint is
// pushed towards `pole` (world). The reach is clamped to 99.95 % of the chain, so a target
// beyond it is missed (tests compare the wrists with their targets).
TwoBone solve_two_bone(const Vec3& root, const Vec3& target, double l1, double l2, const Vec3& pole,
                       const Vec3& axis, const Vec3& bend) {
  Vec3 to_target = target - root;
  double d = to_target.norm();
  const Vec3 n = d > 1e-9 ? Vec3(to_target / d) : Vec3(axis);
  d = std::clamp(d, std::fabs(l1 - l2) + 1e-4, 0.9995 * (l1 + l2));
  Vec3 m = pole - pole.dot(n) * n;
  if (m.norm() < 1e-6) m = n.unitOrthogonal();
  m.normalize();
  const double cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d), -1.0, 1.0);
  const double sin_a = std::sqrt(1.0 - cos_a * cos_a);
  const Vec3 upper_dir = cos_a * n + sin_a * m;
  const Vec3 elbow = root + l1 * upper_dir;
  const Vec3 lower_dir = (root + d * n - elbow) / l2;
  const Vec3 bend_world = sin_a * n - cos_a * m;  // perpendicular to upper_dir, towards the lower
  Eigen::Matrix3d local, world;
  local << axis, bend.cross(axis), bend;
  world << upper_dir, bend_world.cross(upper_dir), bend_world;
  TwoBone out;
  out.upper = Quat(Eigen::Matrix3d(world * local.transpose())).normalized();
  const double flex = std::atan2(lower_dir.dot(bend_world), lower_dir.dot(upper_dir));
  out.lower = (out.upper * Eigen::AngleAxisd(flex, axis.cross(bend))).normalized();
  return out;
}

class Poser {
 public:
  explicit Poser(const Idle& idle) : idle_(idle) {
    trunk(Pose(), 0.0, false);
    chest_rest_ = world_[kSpine2];
  }

  // Local transforms of every joint for the scripted `pose` at time `t_s`; `active` says
  // which arms follow their wrist targets (the others hang from the chest). Writes the
  // wrist and ankle targets used into `wrist_target`/`ankle_target`.
  void solve(const Pose& pose, double t_s, const bool active[2], LocalTransform* local,
             Vec3 wrist_target[2], Vec3 ankle_target[2]) {
    // Where the chest would be without sway: a hanging arm moves with it.
    trunk(pose, t_s, false);
    const Frame chest_base = world_[kSpine2];
    // A hanging arm turns with the trunk only partly (it also hangs by its weight).
    const Quat hang =
        Quat::Identity().slerp(0.4, chest_base.rotation * chest_rest_.rotation.conjugate());
    trunk(pose, t_s, true);
    for (int j = 0; j < kSpine2 + 1; ++j) local[j] = local_[j];
    local[kNeck] = local_[kNeck];
    local[kHead] = local_[kHead];
    local[kHeadEnd] = LocalTransform{offset(kHeadEnd), Quat::Identity()};

    for (int side = 0; side < 2; ++side) {
      Vec3 target = pose.wrist[side];
      if (!active[side]) {
        const Vec3 shoulder_offset = offset(kClavicle[side]) + offset(kUpperArmJoint[side]);
        const Vec3 shoulder_rest = chest_rest_.position + chest_rest_.rotation * shoulder_offset;
        const Vec3 shoulder_base = chest_base.position + chest_base.rotation * shoulder_offset;
        target = shoulder_base + hang * (kWristRest[side] - shoulder_rest);
      }
      for (int a = 0; a < 3; ++a) target[a] += idle_.wrist[side][a].at(t_s);
      wrist_target[side] = target;
      arm(side, target, local);
      ankle_target[side] = pose.ankle[side];
      leg(side, pose.ankle[side], pose.foot_pitch[side], local);
    }
  }

 private:
  // Hips, spine, neck and head; `sway` adds the idle terms.
  void trunk(const Pose& pose, double t_s, bool sway) {
    Vec3 root = Vec3(0.0, kStandY, 0.0) + pose.pelvis_shift;
    double yaw = 0.0, roll = 0.0, breath = 0.0, head_yaw = 0.0, head_pitch = 0.0;
    if (sway) {
      for (int a = 0; a < 3; ++a) root[a] += idle_.root[a].at(t_s);
      yaw = idle_.pelvis_yaw.at(t_s);
      roll = idle_.pelvis_roll.at(t_s);
      breath = idle_.breath.at(t_s);
      head_yaw = idle_.head_yaw.at(t_s);
      head_pitch = idle_.head_pitch.at(t_s);
    }
    local_[kHips] = LocalTransform{root, about_y(yaw) * about_x(pose.pelvis_pitch) * about_z(roll)};
    const Quat spine = about_y(pose.trunk_twist / 3) * about_x((pose.trunk_bend + breath) / 3);
    local_[kSpine] = LocalTransform{offset(kSpine), spine};
    local_[kSpine1] = LocalTransform{offset(kSpine1), spine};
    local_[kSpine2] = LocalTransform{offset(kSpine2), spine};
    // The head keeps looking roughly ahead: it undoes part of the trunk's bend and twist.
    const double bend = pose.trunk_bend + pose.pelvis_pitch;
    const Quat neck = about_y(-0.3 * pose.trunk_twist + 0.5 * head_yaw) *
                      about_x(-0.2 * bend + 0.5 * head_pitch + deg(6));
    const Quat head = about_y(-0.2 * pose.trunk_twist + 0.5 * head_yaw) *
                      about_x(-0.15 * bend + 0.5 * head_pitch - deg(4));
    local_[kNeck] = LocalTransform{offset(kNeck), neck};
    local_[kHead] = LocalTransform{offset(kHead), head};
    world_[kHips] = Frame{local_[kHips].translation, local_[kHips].rotation};
    for (int j = kSpine; j <= kHead; ++j) {
      world_[j] = compose(world_[kJoints[j].parent], local_[j].translation, local_[j].rotation);
    }
  }

  void arm(int side, const Vec3& target, LocalTransform* local) {
    const double s = side_sign(side);
    const Frame& chest = world_[kSpine2];
    // Clavicle: rises for high targets, comes forward for far-forward ones.
    const Vec3 rel = chest.rotation.conjugate() * (target - chest.position);
    const double raise = deg(14) * smoothstep((rel.y() - 0.05) / 0.45);
    const double protract = deg(8) * smoothstep((rel.z() - 0.1) / 0.4);
    const int clav = kClavicle[side];
    local[clav] = LocalTransform{offset(clav), about_z(s * raise) * about_y(-s * protract)};
    const Frame clavicle = compose(chest, offset(clav), local[clav].rotation);
    const int upper = kUpperArmJoint[side];
    const Vec3 shoulder = clavicle.position + clavicle.rotation * offset(upper);
    // The elbow points outwards, down and back.
    const Vec3 pole = chest.rotation * Vec3(s * 0.7, -1.0, -0.4);
    const TwoBone ik = solve_two_bone(shoulder, target, kUpperArm, kForearm, pole,
                                      Vec3(s, 0.0, 0.0), Vec3(0.0, 0.0, 1.0));
    local[upper] =
        LocalTransform{offset(upper), (clavicle.rotation.conjugate() * ik.upper).normalized()};
    const int fore = kForearmJoint[side];
    local[fore] = LocalTransform{offset(fore), (ik.upper.conjugate() * ik.lower).normalized()};
    const int wrist = kWrist[side];
    local[wrist] = LocalTransform{offset(wrist), about_z(-s * deg(10)) * about_x(deg(-8))};
    local[wrist + 1] = LocalTransform{offset(wrist + 1), Quat::Identity()};
  }

  void leg(int side, const Vec3& target, double foot_pitch, LocalTransform* local) {
    const double s = side_sign(side);
    const Frame& hips = world_[kHips];
    const int thigh = kThighJoint[side];
    const Vec3 hip = hips.position + hips.rotation * offset(thigh);
    const TwoBone ik = solve_two_bone(hip, target, kThigh, kShin, Vec3(s * 0.12, 0.0, 1.0),
                                      Vec3(0.0, -1.0, 0.0), Vec3(0.0, 0.0, -1.0));
    local[thigh] =
        LocalTransform{offset(thigh), (hips.rotation.conjugate() * ik.upper).normalized()};
    const int shin = kShinJoint[side];
    local[shin] = LocalTransform{offset(shin), (ik.upper.conjugate() * ik.lower).normalized()};
    const int ankle = kAnkle[side];
    // The foot stays flat on the floor (pointing ahead) unless the script pitches it.
    local[ankle] =
        LocalTransform{offset(ankle), (ik.lower.conjugate() * about_x(foot_pitch)).normalized()};
    local[ankle + 1] = LocalTransform{offset(ankle + 1), about_x(-0.5 * foot_pitch)};
    local[ankle + 2] = LocalTransform{offset(ankle + 2), Quat::Identity()};
  }

  const Idle& idle_;
  LocalTransform local_[kJointCount];
  Frame world_[kJointCount];
  Frame chest_rest_;
};

Skeleton make_skeleton() {
  Skeleton skeleton;
  for (int j = 0; j < kJointCount; ++j) {
    Joint joint;
    joint.name = kJoints[j].name;
    joint.parent = kJoints[j].parent;
    joint.rest_translation = offset(j);
    const bool end =
        joint.name.size() > 4 && joint.name.compare(joint.name.size() - 4, 4, "_end") == 0;
    if (joint.parent < 0) {
      joint.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                        Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
    } else if (!end) {
      joint.channels = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
    }
    skeleton.joints.push_back(std::move(joint));
  }
  return skeleton;
}

}  // namespace

SyntheticTake make_synthetic_take(const SyntheticTakeOptions& options) {
  if (!(options.fps >= 10.0 && options.fps <= 240.0)) {
    throw std::invalid_argument("synthetic take: fps must be in [10, 240]");
  }
  const double fps = options.fps;
  Rng rng(options.seed);
  const Idle idle(rng);
  std::vector<Motion> motions = catalogue(rng);

  // Timeline: 1 s of rest, then each motion followed by a hold of 0.3-1.0 s; 1 s at the end.
  int frame = static_cast<int>(std::lround(1.0 * fps));
  for (std::size_t k = 0; k < motions.size(); ++k) {
    Motion& m = motions[k];
    double total = 0.0;
    for (const Phase& p : m.phases) total += p.duration_s;
    const int length = std::max(1, static_cast<int>(std::lround(total * fps)));
    // Snap the motion to whole frames: it starts and ends exactly on a frame.
    for (Phase& p : m.phases) p.duration_s *= (length / fps) / total;
    m.start_frame = frame;
    m.end_frame = frame + length;
    const double hold = k + 1 == motions.size() ? 1.0 : rng.uniform(0.3, 1.0);
    frame = m.end_frame + static_cast<int>(std::lround(hold * fps));
  }
  const int frame_count = frame + 1;

  SyntheticTake out;
  Take& take = out.take;
  take.source = "synthetic:seed=" + std::to_string(options.seed);
  take.format = TakeFormat::kBvh;
  take.skeleton = make_skeleton();
  take.fps = fps;
  take.frame_count = frame_count;
  take.local.resize(static_cast<std::size_t>(frame_count) * kJointCount);
  take.notes.push_back("synthetic take (labanseg make-sample --seed " +
                       std::to_string(options.seed) + "), " + std::to_string(motions.size()) +
                       " scripted motions");
  const char* path_joints[4] = {"LeftHand", "RightHand", "LeftFoot", "RightFoot"};
  for (const char* name : path_joints) {
    out.paths.push_back(
        ScriptedPath{name, std::vector<Vec3>(static_cast<std::size_t>(frame_count))});
  }

  Poser poser(idle);
  std::size_t next = 0;  // first motion not yet finished
  for (int f = 0; f < frame_count; ++f) {
    while (next < motions.size() && f > motions[next].end_frame) ++next;
    const double t = f / fps;
    Pose pose;
    bool active[2] = {false, false};
    if (next < motions.size() && f >= motions[next].start_frame) {
      const Motion& m = motions[next];
      pose = motion_pose(m, (f - m.start_frame) / fps);
      active[0] = m.arm_active[0];
      active[1] = m.arm_active[1];
    }
    Vec3 wrist[2], ankle[2];
    poser.solve(pose, t, active, &take.local[static_cast<std::size_t>(f) * kJointCount], wrist,
                ankle);
    for (int side = 0; side < 2; ++side) {
      out.paths[static_cast<std::size_t>(side)].target[static_cast<std::size_t>(f)] = wrist[side];
      out.paths[static_cast<std::size_t>(2 + side)].target[static_cast<std::size_t>(f)] =
          ankle[side];
    }
  }

  for (const Motion& m : motions) {
    TruthSpan span;
    span.start_frame = m.start_frame;
    span.end_frame = m.end_frame;
    span.start_s = m.start_frame / fps;
    span.end_s = m.end_frame / fps;
    span.label = m.label;
    span.arm = m.limb;
    out.spans.push_back(std::move(span));
  }
  validate_take(take);
  return out;
}

SyntheticTake write_synthetic_sample(const SyntheticTakeOptions& options,
                                     const std::string& bvh_path, const std::string& truth_path) {
  SyntheticTake sample = make_synthetic_take(options);
  write_bvh(sample.take, bvh_path);
  write_truth_csv(truth_path, sample.spans);
  return sample;
}

}  // namespace labanseg
