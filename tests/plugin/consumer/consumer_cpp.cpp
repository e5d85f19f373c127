// consumer_cpp: uses the installed static runtime (labanseg::runtime) from C++17: loads the
// Effort model and checks it against the linked feature bank. Exit code 0 when it loads.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <labanseg/runtime/effort_model.h>

int main(int argc, char** argv) {
  if (argc != 2) return 1;
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  labanseg::EffortModel model;
  std::string message;
  if (labanseg::EffortModel::load(labanseg::Span<const std::uint8_t>(bytes.data(), bytes.size()),
                                  model, &message) != labanseg::Status::kOk ||
      model.check_feature_bank(&message) != labanseg::Status::kOk) {
    std::fprintf(stderr, "consumer_cpp: %s\n", message.c_str());
    return 1;
  }
  std::printf("consumer_cpp: labanseg::runtime model with %d inputs, %d shift classifiers\n",
              model.input_count(), model.shift_count());
  return 0;
}
