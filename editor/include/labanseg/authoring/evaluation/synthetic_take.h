// The synthetic sample take: a procedural 1.75 m character performing a scripted series of
// short arm motions and two kicks, with the true motion spans as a known answer. It is the
// README's embedded sample (assets/takes/sample.bvh, `labanseg make-sample`) and a test
// fixture for every stage that needs spans it can trust.
//
// The character: BVH joint names (Hips, Spine, Spine1, Spine2, Neck, Head, Left/Right
// Shoulder, Arm, ForeArm, Hand, UpLeg, Leg, Foot, ToeBase, and End Sites "<parent>_end"),
// rest pose a T-pose with every rest_rotation the identity, world Y up, facing +Z, its left
// at +X, lengths in metres (top of the head at 1.75 m when standing).
//
// The script: a fixed catalogue of motions (reach, punch, wave, throw, press, point, pick up,
// with either arm or both; a front kick with each leg) shuffled by the seed, each 0.8-2.5 s
// long, separated by holds of 0.3-1.0 s (1 s before the first and after the last). A motion
// is a series of key poses (wrist and ankle targets, trunk bend/twist, pelvis offset) reached
// with minimum-jerk timing s(u) = 10u^3 - 15u^4 + 6u^5, so end-effector speed is zero at
// every key and bell-shaped between keys; some strokes pass through via points (a throw's
// arc). Its speed expresses Effort: sudden motions (punches, throws) run at 0.7-0.85 of their
// nominal duration, sustained ones (presses, overhead reach) at 1.15-1.35. Limbs are posed by
// analytic two-bone IK (shoulder-elbow-wrist, hip-knee-ankle) so the wrists and ankles land
// exactly on the scripted targets; an arm not taking part follows the trunk. Idle sway and
// breathing (a few millimetres, 0.1-0.9 Hz) run throughout, so no frame is perfectly still.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/io/truth_csv.h"

namespace labanseg {

// The seed of assets/takes/sample.bvh.
constexpr std::uint64_t kDefaultSampleSeed = 2015;

struct SyntheticTakeOptions {
  std::uint64_t seed = kDefaultSampleSeed;  // same seed, same take (bit for bit)
  double fps = 30.0;                        // native frame rate, in [10, 240]
};

// Where one end effector was driven on every native frame.
struct ScriptedPath {
  std::string joint;                    // "LeftHand", "RightHand", "LeftFoot", "RightFoot"
  std::vector<Eigen::Vector3d> target;  // world position in metres, one per native frame
};

struct SyntheticTake {
  Take take;  // format kBvh, source "synthetic:seed=N"
  // The true motions in time order, non-overlapping: native frames (0-based, inclusive) and
  // seconds, label ("reach", "punch", "wave", "throw", "press", "point", "pick_up", "kick"),
  // arm ("left", "right", "both", "left_leg", "right_leg"). A span starts on the last frame
  // of rest before the motion and ends on the first frame back at rest.
  std::vector<TruthSpan> spans;
  std::vector<ScriptedPath> paths;  // wrists and ankles, in that order
};

// Builds the take. Throws std::invalid_argument for an fps outside [10, 240].
SyntheticTake make_synthetic_take(const SyntheticTakeOptions& options = {});

// `labanseg make-sample`: builds the take and writes it as BVH (write_bvh) and its spans as
// a truth CSV (write_truth_csv), each atomically; returns what it wrote. Throws InputError
// naming the file that could not be written.
SyntheticTake write_synthetic_sample(const SyntheticTakeOptions& options,
                                     const std::string& bvh_path, const std::string& truth_path);

}  // namespace labanseg
