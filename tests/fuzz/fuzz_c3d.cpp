// libFuzzer entry for the C3D reader: any input must give a Take that passes validate_take
// (and runs through forward kinematics) or an InputError; anything else (a crash, a sanitizer
// report, another exception type, a hang, a giant allocation) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "labanseg/authoring/io/c3d_loader.h"
#include "labanseg/authoring/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const labanseg::Take take = labanseg::parse_c3d(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.c3d");
    if (take.local.size() <= (std::size_t(1) << 20)) {
      const labanseg::WorldTracks world = labanseg::forward_kinematics(take);
      if (world.position.size() != take.local.size()) __builtin_trap();
    }
  } catch (const labanseg::InputError&) {
    // Expected for malformed input.
  }
  return 0;
}
