// libFuzzer entry for the ASF/AMC reader. The input is the ASF text, a NUL byte, then the AMC
// text (no NUL: all of it is the ASF and the AMC is empty), as seed_corpus.sh builds the seeds.
// Any outcome but a take or an InputError (a crash, a hang, another exception, a sanitizer
// report) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "labanseg/authoring/io/asf_amc_loader.h"
#include "labanseg/authoring/io/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  const void* nul = size > 0 ? std::memchr(text, '\0', size) : nullptr;
  const std::size_t asf_size =
      nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - text) : size;
  const std::string_view asf(text, asf_size);
  const std::string_view amc =
      nul ? std::string_view(text + asf_size + 1, size - asf_size - 1) : std::string_view();
  try {
    const labanseg::Take take = labanseg::parse_asf_amc(asf, "fuzz.asf", amc, "fuzz.amc");
    const labanseg::WorldTracks world = labanseg::forward_kinematics(take);
    if (world.position.size() != take.local.size()) __builtin_trap();
  } catch (const labanseg::InputError&) {
  }
  return 0;
}
