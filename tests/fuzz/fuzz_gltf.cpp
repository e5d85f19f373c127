// libFuzzer entry for the glTF / GLB reader: any input must give a Take that passes
// validate_take (and runs through forward kinematics) or an InputError; anything else (a
// crash, a sanitizer report, another exception type, a hang, a giant allocation) is a bug.
// The path names a folder that does not exist, so URIs to external buffers fail to load
// instead of reading local files.
//
// Resampling makes a take from a few keyframe bytes, so the work per input is bounded by the
// sample budget, not by the input's size: with the default budget (10 million) one 1.4 KB input
// resampled 3.9 million frames and took 22 s under ASan + UBSan + coverage (a libFuzzer timeout in
// CI, 2026-12-18; 0.8 s in a Release build). The fuzzer asks for kFuzzSamples instead: every
// code path, the refusal included, at a cost per input well under the 10 s timeout.
#include <cstddef>
#include <cstdint>
#include <string>

#include "labanseg/authoring/io/gltf_loader.h"
#include "labanseg/authoring/io/input_error.h"

constexpr std::uint64_t kFuzzSamples = 200'000;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const labanseg::Take take = labanseg::parse_gltf(
        std::string(reinterpret_cast<const char*>(data), size), "/nonexistent-fuzz-dir/fuzz.gltf",
        "", 30.0, kFuzzSamples);
    const labanseg::WorldTracks world = labanseg::forward_kinematics(take);  // <= kFuzzSamples
    if (world.position.size() != take.local.size()) __builtin_trap();
  } catch (const labanseg::InputError&) {
    // Expected for malformed input.
  }
  return 0;
}
