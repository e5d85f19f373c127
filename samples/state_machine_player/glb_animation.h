// Reading a labanseg export (.glb) the way a game would: tinygltf and Eigen, no labanseg library.
// Holds the node tree, the skin's joints and each animation's channels, and samples a pose:
// node TRS at a time (LINEAR: translations lerped, rotations slerped, clamped at both ends)
// composed down the node tree into world positions (forward kinematics on the glTF nodes).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace tinygltf {
class Model;
}

namespace sample {

struct Channel {
  int node = 0;
  bool rotation = false;      // else translation
  std::vector<float> times;   // seconds, increasing
  std::vector<float> values;  // 4 (x, y, z, w) or 3 floats per key
};

struct Clip {
  std::string name;
  double duration_s = 0.0;  // last key time
  std::vector<Channel> channels;
  std::string effort;  // winning Effort elements from the extras, e.g. "direct sudden"
};

// The state machine stored in the scene's extras (docs/export.md): states play clips — one, or
// one of their variations (the instances of a motion type), picked in sequence or at random
// each time the state is entered; transitions fire on "on_end", "effort" (value: an element
// such as "sudden") or "event".
struct Transition {
  int from = 0, to = 0;  // state indices
  std::string kind, value;
};
struct StateMachine {
  std::vector<std::string> states;
  std::vector<int> state_clip;  // clip index per state (its first variation)
  // Per state: the clips it may play, in take order (just state_clip when the file has no
  // "variations": exports before motion types), and whether it picks them at random.
  std::vector<std::vector<int>> state_variations;
  std::vector<bool> state_random;
  std::vector<Transition> transitions;
  int initial = 0;
};

struct NodeTrs {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

class GlbAnimation {
 public:
  // Reads `path`; returns false with `error` set when the file cannot be read or is not a
  // labanseg export (no skin, a sampler that is not LINEAR, scale or matrix on a node, no
  // state machine or one naming a state, clip or variation that does not exist, or an order
  // other than "sequence" and "random").
  bool load(const std::string& path, std::string& error);

  const std::vector<Clip>& clips() const { return clips_; }
  const std::vector<int>& joints() const { return joints_; }  // node indices of the skin
  const std::string& node_name(int node) const { return names_[static_cast<std::size_t>(node)]; }
  const StateMachine& state_machine() const { return machine_; }

  // World positions (metres, Y up) of every node with clip `clip` at `time_s`.
  void sample(int clip, double time_s, std::vector<Eigen::Vector3d>& world) const;

 private:
  std::vector<std::string> names_;
  std::vector<NodeTrs> rest_;
  std::vector<int> parent_;  // -1 for a scene root
  std::vector<int> order_;   // parents before children
  std::vector<int> joints_;
  std::vector<Clip> clips_;
  StateMachine machine_;
};

}  // namespace sample
