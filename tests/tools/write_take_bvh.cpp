// Writes any take labanseg reads as BVH (bvh_writer.h), optionally only its first frames, for
// cross-checks by tools that read BVH (tests/blender/fbx_roundtrip_check.py: Blender imports it
// and exports FBX).
//
// Usage: write_take_bvh TAKE OUT.bvh [FRAMES]
//   FRAMES: keep native frames 1..FRAMES (default: all).
// Exit code 0 on success; 1 with a one-line error on stderr.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "labanseg/authoring/io/bvh_writer.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: write_take_bvh TAKE OUT.bvh [FRAMES]\n");
    return 2;
  }
  try {
    labanseg::Take take = labanseg::load_take(argv[1]);
    if (argc == 4) {
      const long frames = std::strtol(argv[3], nullptr, 10);
      if (frames < 1)
        throw labanseg::InputError(std::string("FRAMES must be a positive count: ") + argv[3]);
      if (frames < take.frame_count) {
        take.frame_count = static_cast<int>(frames);
        take.local.resize(static_cast<std::size_t>(frames) * take.skeleton.joints.size());
        if (!take.present.empty()) take.present.resize(take.local.size());
      }
    }
    labanseg::write_bvh(take, argv[2]);
    std::printf("wrote %s: %d frames at %g fps, %d joints\n", argv[2], take.frame_count, take.fps,
                take.skeleton.joint_count());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write_take_bvh: %s\n", e.what());
    return 1;
  }
}
