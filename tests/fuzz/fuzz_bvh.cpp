// libFuzzer entry for the BVH reader: any input must give a Take that passes validate_take (and
// runs through forward kinematics) or an InputError; anything else (a crash, a sanitizer report,
// another exception type, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "labanseg/authoring/io/bvh_loader.h"
#include "labanseg/authoring/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const labanseg::Take take = labanseg::parse_bvh(text, "fuzz.bvh");
    // Keep each run fast: forward kinematics only for takes of modest size.
    if (static_cast<std::size_t>(take.frame_count) * take.local.size() <= (std::size_t(1) << 20)) {
      const labanseg::WorldTracks world = labanseg::forward_kinematics(take);
      if (world.position.size() != take.local.size()) __builtin_trap();
    }
  } catch (const labanseg::InputError&) {
    // Expected for malformed input.
  }
  return 0;
}
