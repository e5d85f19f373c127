// libFuzzer entry for the FBX reader: any input must give a Take that passes validate_take (and
// runs through forward kinematics) or an InputError; anything else (a crash, a sanitizer report,
// another exception type, a hang, a giant allocation) is a bug.
//
// What this reaches: our checks (header, version, size, connections), the guarded read (Assimp
// runs first in a forked child, isolated_call.h, so a crash or hang inside it must come back
// as an InputError naming what happened), and our use of Assimp's scene (node tree, helper
// folding, channel keys, sampling, conventions). Assimp itself is Debian's shared library,
// built without coverage or sanitizer instrumentation: libFuzzer sees no edges inside its FBX
// parser, so mutations are guided by our code only, and a memory error inside Assimp is found
// only when it crashes the child outright (ASan does not see its heap accesses). Fuzzing
// Assimp properly needs an instrumented build of it, which this project does not vendor.
//
// As for glTF, a few curve keys can span days: the fuzzer asks for kFuzzSamples frames x joints
// at most, so the cost per input stays well under libFuzzer's timeout.
#include <cstddef>
#include <cstdint>
#include <string>

#include "labanseg/authoring/io/fbx_loader.h"
#include "labanseg/authoring/io/input_error.h"

constexpr std::uint64_t kFuzzSamples = 200'000;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const labanseg::Take take = labanseg::parse_fbx(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.fbx", "", kFuzzSamples);
    const labanseg::WorldTracks world = labanseg::forward_kinematics(take);  // <= kFuzzSamples
    if (world.position.size() != take.local.size()) __builtin_trap();
  } catch (const labanseg::InputError&) {
    // Expected for malformed input.
  }
  return 0;
}
