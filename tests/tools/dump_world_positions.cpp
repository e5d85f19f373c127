// Prints a take's world joint positions as JSON, for checks by tools nobody here wrote
// (tests/js/check_bvh_fk.mjs compares them with three.js).
//
// Usage: dump_world_positions TAKE
// Output (stdout, one JSON object):
//   {"source", "fps", "frame_count", "notes": [...],
//    "joints": [{"name", "parent" (index or -1), "channels" (count), "position_channels" (bool),
//                "rest_translation": [x,y,z]}],
//    "positions": [x, y, z, ...]}   metres, frame-major: (frame * joint_count + joint) * 3
// Exit code 0 on success; 1 with a one-line error on stderr when the take cannot be read.
#include <cstdio>
#include <exception>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/io/take_loader.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dump_world_positions TAKE\n");
    return 2;
  }
  try {
    const labanseg::Take take = labanseg::load_take(argv[1]);
    const labanseg::WorldTracks world = labanseg::forward_kinematics(take);
    nlohmann::json out;
    out["source"] = take.source;
    out["fps"] = take.fps;
    out["frame_count"] = take.frame_count;
    out["notes"] = take.notes;
    nlohmann::json joints = nlohmann::json::array();
    for (const labanseg::Joint& joint : take.skeleton.joints) {
      const Eigen::Vector3d& t = joint.rest_translation;
      bool position_channels = false;
      for (const labanseg::Channel c : joint.channels) {
        position_channels = position_channels || c == labanseg::Channel::kXposition ||
                            c == labanseg::Channel::kYposition ||
                            c == labanseg::Channel::kZposition;
      }
      joints.push_back({{"name", joint.name},
                        {"parent", joint.parent},
                        {"channels", joint.channels.size()},
                        {"position_channels", position_channels},
                        {"rest_translation", {t.x(), t.y(), t.z()}}});
    }
    out["joints"] = joints;
    std::vector<double> positions;
    positions.reserve(world.position.size() * 3);
    for (const Eigen::Vector3d& p : world.position) {
      positions.insert(positions.end(), {p.x(), p.y(), p.z()});
    }
    out["positions"] = positions;
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const labanseg::InputError& e) {
    std::fprintf(stderr, "dump_world_positions: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dump_world_positions: unexpected error: %s\n", e.what());
    return 1;
  }
}
