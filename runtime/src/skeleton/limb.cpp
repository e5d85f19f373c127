#include "labanseg/runtime/limb.h"

namespace labanseg {

const char* limb_name(Limb limb) {
  switch (limb) {
    case Limb::kRightArm: return "right_arm";
    case Limb::kLeftArm: return "left_arm";
    case Limb::kRightLeg: return "right_leg";
    case Limb::kLeftLeg: return "left_leg";
    default: return "unknown";
  }
}

bool is_left(Limb limb) { return limb == Limb::kLeftArm || limb == Limb::kLeftLeg; }
bool is_leg(Limb limb) { return limb == Limb::kRightLeg || limb == Limb::kLeftLeg; }

LimbFrame limb_frame(const RolePose& body, Limb limb) {
  RolePose pose;
  if (is_left(limb)) {
    mirror_pose(body, pose);  // the left limb now sits on the right, x negated
  } else {
    pose = body;
  }
  LimbFrame f;
  if (is_leg(limb)) {
    f.proximal = pose[JointRole::kRightHip];
    f.middle = pose[JointRole::kRightKnee];
    f.distal = pose[JointRole::kRightAnkle];
  } else {
    f.proximal = pose[JointRole::kRightShoulder];
    f.middle = pose[JointRole::kRightElbow];
    f.distal = pose[JointRole::kRightWrist];
  }
  f.head = pose[JointRole::kHead];
  f.pelvis = pose[JointRole::kPelvis];
  return f;
}

void limb_track(Span<const RolePose> body, Limb limb, Span<LimbFrame> out) {
  const std::size_t n = body.size() < out.size() ? body.size() : out.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = limb_frame(body[i], limb);
}

}  // namespace labanseg
