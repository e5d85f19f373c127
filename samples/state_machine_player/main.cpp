// state_machine_player — plays the state machine of a labanseg export (.glb) as a game would:
// it starts in the initial state, plays that state's clip, and follows transitions when their
// condition holds — the clip ending (on_end), the game reporting an Effort element of the
// player's motion (effort, e.g. the runtime's segment event says "sudden"), or a named game
// event (event). A state holding the variations of a motion type (eight kicks in one kick state)
// picks one each time it is entered: the next in take order (sequence) or one at random (a
// seeded generator, --seed), and says which. Inputs are scripted on the command line. Every simulation step samples the
// pose (forward kinematics on the glTF nodes); the pose is summarised when a state is entered
// and left. Reads the file with tinygltf only (glb_animation.h): copy both files into a game.
//
// Usage: state_machine_player FILE.glb [--input SECONDS:effort:ELEMENT]... [--input
// SECONDS:event:NAME]...
//                             [--seconds S (default 20)] [--rate HZ (default 30)] [--seed N (default 1)]
// Exit code 0 after the run, 1 when the file cannot be read or a pose is not finite, 2 for a
// bad command line. The run stops after S seconds, or earlier when a clip has ended with no
// on_end transition and no input is left.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "glb_animation.h"

namespace {

struct Input {
  double time_s = 0.0;
  std::string kind;  // "effort" or "event"
  std::string value;
};

bool parse_input(const std::string& text, Input& input) {
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos) return false;
  char* end = nullptr;
  input.time_s = std::strtod(text.c_str(), &end);
  input.kind = text.substr(a + 1, b - a - 1);
  input.value = text.substr(b + 1);
  return end == text.c_str() + a && std::isfinite(input.time_s) && input.time_s >= 0.0 &&
         (input.kind == "effort" || input.kind == "event") && !input.value.empty();
}

int usage(const char* message) {
  std::fprintf(stderr,
               "state_machine_player: %s\nusage: state_machine_player FILE.glb [--input "
               "SECONDS:effort:ELEMENT] "
               "[--input SECONDS:event:NAME] [--seconds S] [--rate HZ] [--seed N]\n",
               message);
  return 2;
}

// Prints where the skeleton is: the root joint, and at a clip's end (or when it is left) the
// joint that moved furthest from the clip's first pose.
void print_pose(const sample::GlbAnimation& glb, const std::vector<Eigen::Vector3d>& world,
                const std::vector<Eigen::Vector3d>& clip_start, const char* what,
                double clip_time_s) {
  const int root = glb.joints().front();
  const Eigen::Vector3d& r = world[static_cast<std::size_t>(root)];
  std::printf("           %-5s clip %.3f s: root '%s' at (%.3f, %.3f, %.3f) m", what, clip_time_s,
              glb.node_name(root).c_str(), r.x(), r.y(), r.z());
  if (clip_time_s > 0.0) {
    int moved = root;
    double distance = -1.0;
    for (int j : glb.joints()) {
      const double d =
          (world[static_cast<std::size_t>(j)] - clip_start[static_cast<std::size_t>(j)]).norm();
      if (d > distance) {
        distance = d;
        moved = j;
      }
    }
    std::printf(", '%s' moved furthest: %.3f m", glb.node_name(moved).c_str(), distance);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("expected FILE.glb");
  std::vector<Input> inputs;
  double seconds = 20.0, rate = 30.0;
  unsigned long seed = 1;  // of the generator random states pick their variations with
  for (int i = 2; i < argc; i += 2) {
    const std::string option = argv[i];
    if (i + 1 >= argc) return usage(("missing the value of " + option).c_str());
    const std::string value = argv[i + 1];
    if (option == "--input") {
      Input input;
      if (!parse_input(value, input)) return usage(("bad --input '" + value + "'").c_str());
      inputs.push_back(input);
    } else if (option == "--seconds") {
      seconds = std::atof(value.c_str());
      if (!(seconds > 0.0 && seconds <= 3600.0)) return usage("--seconds is in (0, 3600]");
    } else if (option == "--seed") {
      char* end = nullptr;
      seed = std::strtoul(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0') return usage("--seed is a non-negative integer");
    } else if (option == "--rate") {
      rate = std::atof(value.c_str());
      if (!(rate >= 1.0 && rate <= 1000.0)) return usage("--rate is in [1, 1000]");
    } else {
      return usage(("unknown option " + option).c_str());
    }
  }
  std::stable_sort(inputs.begin(), inputs.end(),
                   [](const Input& a, const Input& b) { return a.time_s < b.time_s; });

  sample::GlbAnimation glb;
  std::string error;
  if (!glb.load(argv[1], error)) {
    while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    std::fprintf(stderr, "state_machine_player: %s\n", error.c_str());
    return 1;
  }
  const sample::StateMachine& machine = glb.state_machine();
  std::printf(
      "%s: %zu clips, %zu joints; state machine: %zu states, %zu transitions, initial '%s'\n",
      argv[1], glb.clips().size(), glb.joints().size(), machine.states.size(),
      machine.transitions.size(),
      machine.states[static_cast<std::size_t>(machine.initial)].c_str());

  // Time is counted in whole steps so that it does not drift: t = step / rate.
  const long long last_step = static_cast<long long>(std::floor(seconds * rate + 1e-9));
  int state = machine.initial;
  long long step = 0, clip_start = 0;
  double t = 0.0, clip_time = 0.0;
  std::size_t next_input = 0;
  long long poses = 0;
  std::vector<Eigen::Vector3d> world, clip_start_pose;
  std::string visited;
  // Variations: the clip the current state plays, how often each state was entered (sequence
  // order), and the generator of random states.
  int playing = 0;
  std::vector<std::size_t> entered(machine.states.size(), 0);
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));

  const auto enter = [&](int s, const std::string& why) {
    state = s;
    clip_start = step;
    clip_time = 0.0;
    const std::vector<int>& variations = machine.state_variations[static_cast<std::size_t>(s)];
    const std::size_t n = variations.size();
    std::size_t pick = entered[static_cast<std::size_t>(s)]++ % n;
    if (machine.state_random[static_cast<std::size_t>(s)]) {
      pick = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    }
    playing = variations[pick];
    const sample::Clip& clip = glb.clips()[static_cast<std::size_t>(playing)];
    std::string variation;
    if (n > 1) {
      variation = " variation " + std::to_string(pick + 1) + "/" + std::to_string(n) +
                  (machine.state_random[static_cast<std::size_t>(s)] ? " (random)" : " (sequence)");
    }
    std::printf("t=%7.3f s  play '%s'%s (clip '%s', %.3f s, effort: %s) [%s]\n", t,
                machine.states[static_cast<std::size_t>(s)].c_str(), variation.c_str(), clip.name.c_str(),
                clip.duration_s, clip.effort.empty() ? "none" : clip.effort.c_str(), why.c_str());
    visited += (visited.empty() ? "" : " -> ") + machine.states[static_cast<std::size_t>(s)];
    if (n > 1) visited += "[" + clip.name + "]";
    glb.sample(playing, 0.0, clip_start_pose);
    print_pose(glb, clip_start_pose, clip_start_pose, "start", 0.0);
  };
  // The first transition leaving the current state whose condition is (kind, value), or -1.
  const auto find_transition = [&](const std::string& kind, const std::string& value) {
    for (std::size_t k = 0; k < machine.transitions.size(); ++k) {
      const sample::Transition& tr = machine.transitions[k];
      if (tr.from == state && tr.kind == kind && (kind == "on_end" || tr.value == value))
        return tr.to;
    }
    return -1;
  };

  enter(state, "initial");
  while (step < last_step) {
    // Inputs due by now: each may trigger a transition out of the current state.
    for (; next_input < inputs.size() && inputs[next_input].time_s <= t + 1e-9; ++next_input) {
      const Input& in = inputs[next_input];
      const int to = find_transition(in.kind, in.value);
      if (to < 0) {
        std::printf("t=%7.3f s  %s '%s' ignored: no transition from '%s' on it\n", t,
                    in.kind.c_str(), in.value.c_str(),
                    machine.states[static_cast<std::size_t>(state)].c_str());
        continue;
      }
      glb.sample(playing, clip_time, world);
      print_pose(glb, world, clip_start_pose, "leave", clip_time);
      enter(to, in.kind + " '" + in.value + "'");
    }
    glb.sample(playing,
               std::min(clip_time, glb.clips()[static_cast<std::size_t>(playing)].duration_s),
               world);
    ++poses;
    for (int j : glb.joints()) {
      if (!world[static_cast<std::size_t>(j)].allFinite()) {
        std::fprintf(stderr, "state_machine_player: joint '%s' is not finite at t=%.3f s\n",
                     glb.node_name(j).c_str(), t);
        return 1;
      }
    }
    ++step;
    t = static_cast<double>(step) / rate;
    clip_time = static_cast<double>(step - clip_start) / rate;
    // The clip ends on the step that reaches its duration (afterwards it holds its last pose).
    const double duration = glb.clips()[static_cast<std::size_t>(playing)].duration_s;
    // Key times are 32-bit floats: compare within their precision.
    const double eps = 1e-6 * std::max(1.0, duration);
    const bool ends_now = clip_time + eps >= duration && clip_time - 1.0 / rate + eps < duration;
    if (!ends_now) continue;
    glb.sample(playing, duration, world);
    print_pose(glb, world, clip_start_pose, "end", duration);
    const int to = find_transition("on_end", "");
    if (to >= 0) {
      enter(to, "on_end");
    } else if (next_input >= inputs.size()) {
      std::printf("t=%7.3f s  '%s' ended with no on_end transition and no input left: stop\n", t,
                  machine.states[static_cast<std::size_t>(state)].c_str());
      break;
    } else {
      std::printf("t=%7.3f s  '%s' ended: holding its last pose until an input moves on\n", t,
                  machine.states[static_cast<std::size_t>(state)].c_str());
    }
  }
  std::printf("states visited: %s\n", visited.c_str());
  std::printf("sampled %lld poses over %.3f s at %g Hz\n", poses, t, rate);
  return 0;
}
