// From a training run to the runtime model: the built model computes what the trained nets
// compute (PCA folded into the first layer), the file round trip is bit-exact, training is
// deterministic whatever the thread count, and corrupt or wrong-version files are refused.
#include <doctest/doctest.h>

#include <fstream>
#include <iterator>

#include "effort_synthetic.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "test_data.h"

using namespace labanseg;

namespace {

EffortTrainedModel train_synthetic(bool pca, int threads) {
  const EffortTrainingSet set = test::synthetic_effort_set(20, 3, 24);
  EffortTrainOptions o = test::fast_effort_options();
  o.pca = pca;
  o.pca_variance = 0.9;
  o.threads = threads;
  o.fixed_k = 6;
  o.fixed_hidden = 3;
  return train_effort_model(set, o);
}

// The runtime model's unshifted outputs vs the trained nets for every clip.
void check_model_matches_nets(const EffortTrainedModel& trained, const EffortModel& model) {
  const EffortTrainingSet set = test::synthetic_effort_set(20, 3, 24);
  const std::vector<int>& cols = trained.selection.union_features;
  REQUIRE(model.input_count() == static_cast<int>(cols.size()));
  for (int shift : {0, model.unshifted_index(), model.shift_count() - 1}) {
    const int s = trained.options.max_shift;
    const int i = shift / (2 * s + 1) - s, j = shift % (2 * s + 1) - s;
    const Eigen::MatrixXd xs = trained.scaling.apply(set.features(i, j, cols), set.group, cols);
    std::vector<float> scratch(model.scratch_size(1));
    for (int c = 0; c < set.clip_count(); c += 7) {
      std::vector<float> x(cols.size());
      for (std::size_t k = 0; k < cols.size(); ++k)
        x[k] = static_cast<float>(xs(c, static_cast<Eigen::Index>(k)));
      float out[12];
      REQUIRE(model.evaluate(shift, Span<const float>(x), Span<float>(out), Span<float>(scratch)) ==
              Status::kOk);
      for (int f = 0; f < kEffortFactorCount; ++f) {
        const Eigen::MatrixXd in = factor_inputs(trained.selection.factor[f], xs.row(c), cols);
        const Eigen::MatrixXd y =
            mlp_forward(trained.nets[f][static_cast<std::size_t>(shift)].net, in);
        for (int e = 0; e < 3; ++e) CHECK(out[3 * f + e] == doctest::Approx(y(0, e)).epsilon(1e-4));
      }
    }
  }
}

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("a built model computes what the trained nets compute, with PCA folded in") {
  for (bool pca : {false, true}) {
    CAPTURE(pca);
    const EffortTrainedModel trained = train_synthetic(pca, 2);
    CHECK(trained.nets[0].size() == 9);
    if (pca) CHECK(trained.selection.factor[0].pca_model.kept() < 6);
    const RawEffortModel raw = build_raw_effort_model(trained, 24, 77, "synthetic");
    CHECK(raw.factor_inputs[1].size() == 6);  // K inputs, whatever PCA did
    const std::vector<std::uint8_t> bytes = serialize_effort_model(raw);
    EffortModel model;
    std::string msg;
    REQUIRE_MESSAGE(EffortModel::load(Span<const std::uint8_t>(bytes.data(), bytes.size()), model,
                                      &msg) == Status::kOk,
                    msg);
    CHECK(model.standardization() == EffortStandardization::kPerGroup);
    check_model_matches_nets(trained, model);
  }
}

TEST_CASE("the model file round trip is bit-exact") {
  const EffortTrainedModel trained = train_synthetic(true, 2);
  const RawEffortModel raw = build_raw_effort_model(trained, 24, 0xfeedull, "round trip");
  const std::string dir = test::scratch_dir("effort_model_file");
  const std::string path = dir + "/m.lsm";
  write_effort_model_file(path, raw);
  const std::vector<std::uint8_t> bytes = file_bytes(path);
  CHECK(bytes == serialize_effort_model(raw));
  const EffortModel loaded = read_effort_model_file(path);
  const RawEffortModel back = raw_effort_model(loaded);
  CHECK(back == raw);
  CHECK(serialize_effort_model(back) == bytes);
  // Writing what was read gives the same file again.
  write_effort_model_file(dir + "/again.lsm", back);
  CHECK(file_bytes(dir + "/again.lsm") == bytes);
}

TEST_CASE("training gives the same model file for a seed whatever the thread count") {
  const RawEffortModel one = build_raw_effort_model(train_synthetic(false, 1), 24, 1, "d");
  const RawEffortModel two = build_raw_effort_model(train_synthetic(false, 2), 24, 1, "d");
  CHECK(serialize_effort_model(one) == serialize_effort_model(two));
}

TEST_CASE("corrupt and wrong-version model files are refused with the path and byte") {
  const RawEffortModel raw = build_raw_effort_model(train_synthetic(false, 2), 24, 1, "c");
  std::vector<std::uint8_t> bytes = serialize_effort_model(raw);
  const std::string dir = test::scratch_dir("effort_model_bad");
  auto write = [&](const std::string& name, const std::vector<std::uint8_t>& b) {
    std::ofstream(dir + "/" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return dir + "/" + name;
  };
  std::vector<std::uint8_t> corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x01;
  Status status = Status::kOk;
  const std::string corrupt_path = write("corrupt.lsm", corrupt);
  CHECK_THROWS_WITH_AS(
      read_effort_model_file(corrupt_path, &status),
      doctest::Contains((corrupt_path + ": effort model: byte 24: payload checksum").c_str()),
      InputError);
  CHECK(status == Status::kCorruptData);
  std::vector<std::uint8_t> version = bytes;
  version[8] = 9;
  const std::string version_path = write("version.lsm", version);
  CHECK_THROWS_WITH_AS(read_effort_model_file(version_path, &status),
                       doctest::Contains("format version 9"), InputError);
  CHECK(status == Status::kVersionMismatch);
  CHECK_THROWS_WITH_AS(read_effort_model_file(write("empty.lsm", {})),
                       doctest::Contains("shorter than the 32-byte header"), InputError);
  CHECK_THROWS_AS(read_effort_model_file(dir + "/missing.lsm"), InputError);
  // The writer refuses inconsistent raw models instead of writing a bad file.
  RawEffortModel broken = raw;
  broken.nets[2].pop_back();
  CHECK_THROWS_AS(serialize_effort_model(broken), std::invalid_argument);
}

TEST_CASE("the committed default model loads and was built for the linked feature bank") {
  // If this fails after a feature bank change, regenerate the model:
  //   labanseg train --out assets/models/effort.lsm   (assets/README.md)
  const std::string path = test::source_path("assets/models/effort.lsm");
  const EffortModel model = read_effort_model_file(path);
  std::string message;
  CHECK_MESSAGE(model.check_feature_bank(&message) == Status::kOk, message);
  CHECK(model.max_shift() == 5);
  CHECK(model.shift_count() == 121);
  CHECK(model.standardization() == EffortStandardization::kPerGroup);
  CHECK(model.description().find("labanseg train --restarts 20 --max-shift 5 --seed 1") == 0);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    CHECK(model.hidden_count(static_cast<EffortFactor>(f)) >= 2);
    CHECK(model.factor_inputs(static_cast<EffortFactor>(f)).size() >= 2);
  }
}
