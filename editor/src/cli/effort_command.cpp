// `labanseg effort TAKE...`: the Effort of whole takes (or one frame range) by the unshifted
// classifier of a trained model: its 12 outputs and the winning element per factor.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_args.h"
#include "commands.h"
#include "effort_model_path.h"
#include "labanseg/authoring/effort/effort_corpus.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/runtime/feature_bank.h"

namespace labanseg::cli {
namespace {

struct TakeEffort {
  std::string path;
  Limb arm = Limb::kRightArm;
  int first30 = 0, last30 = 0;            // classifier frames read
  int first_native = 0, last_native = 0;  // 1-based native frames
  double fps = 0.0;
  std::vector<float> features;  // the model's inputs, raw then standardised
  float outputs[kEffortOutputCount] = {};
};

int to_frames30(int native_1based, double native_fps) {
  return static_cast<int>(std::lround((native_1based - 1) / native_fps * 30.0));
}

}  // namespace

int run_effort(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--json", "--no-standardize"});
  args.allow_only(
      {"--json", "--no-standardize", "--model", "--start-frame", "--end-frame", "--arm", "--roles"});
  if (args.positional().empty()) throw UsageError{"expected at least one TAKE file"};
  if (args.has("--start-frame") != args.has("--end-frame")) {
    throw UsageError{"--start-frame and --end-frame go together"};
  }
  const std::string arm_choice = args.value("--arm", "auto");
  if (arm_choice != "auto" && arm_choice != "left" && arm_choice != "right") {
    throw UsageError{"--arm expects auto, left or right"};
  }
  const bool ranged = args.has("--start-frame");
  const long long start_frame = args.integer("--start-frame", 0);
  const long long end_frame = args.integer("--end-frame", 0);
  if (ranged && (start_frame < 1 || end_frame < start_frame)) {
    throw UsageError{"expected 1 <= --start-frame <= --end-frame (native frames, 1-based)"};
  }

  const std::string model_path = effort_model_path(args.value("--model"));
  const EffortModel model = read_effort_model_file(model_path);
  std::string message;
  if (model.check_feature_bank(&message) != Status::kOk)
    throw InputError::in_file(model_path, message);
  const Span<const std::int32_t> inputs = model.input_features();
  const std::vector<int> columns(inputs.begin(), inputs.end());
  const int u = model.input_count();

  std::vector<TakeEffort> takes;
  for (const std::string& path : args.positional()) {
    const Take take = load_take(path);
    // One --roles file applies to every take.
    const std::string roles_path = args.value("--roles");
    const RoleMap roles = take_roles(take, roles_path);
    require_roles(take, roles, roles_path);
    const BodyTracks tracks = make_body_tracks(take, roles);
    TakeEffort t;
    t.path = path;
    t.fps = take.fps;
    t.arm = arm_choice == "left"    ? Limb::kLeftArm
            : arm_choice == "right" ? Limb::kRightArm
                                    : acting_arm(tracks);
    const int n30 = tracks.frame_count();
    if (ranged) {
      if (end_frame > take.frame_count) {
        throw InputError::in_file(path, "--end-frame " + std::to_string(end_frame) +
                                            " is beyond the take's " +
                                            std::to_string(take.frame_count) + " frames");
      }
      t.first_native = static_cast<int>(start_frame);
      t.last_native = static_cast<int>(end_frame);
      t.first30 = std::min(to_frames30(t.first_native, take.fps), n30 - 1);
      t.last30 = std::min(to_frames30(t.last_native, take.fps), n30 - 1);
    } else {
      t.first_native = 1;
      t.last_native = take.frame_count;
      t.first30 = 0;
      t.last30 = n30 - 1;
    }
    if (t.last30 - t.first30 < 1) {
      throw InputError::in_file(path, "the range holds fewer than 2 frames at 30 Hz");
    }
    const std::vector<LimbFrame> track = limb_track_of(tracks, t.arm);
    FeatureBank bank;
    const Status prepared = bank.prepare(Span<const LimbFrame>(track), 0);
    if (prepared != Status::kOk)
      throw InputError::in_file(path, std::string("feature bank: ") + status_message(prepared));
    t.features.resize(static_cast<std::size_t>(u));
    const Status s = bank.evaluate_selected(t.first30, t.last30, Span<const int>(columns),
                                            Span<float>(t.features));
    if (s != Status::kOk)
      throw InputError::in_file(path, std::string("feature bank: ") + status_message(s));
    takes.push_back(std::move(t));
  }

  // Standardisation: over the takes classified (the model's default when it was trained per
  // action), else with the training set's statistics.
  const bool across_takes = model.standardization() == EffortStandardization::kPerGroup &&
                            !args.flag("--no-standardize") && takes.size() >= 2;
  std::vector<float> rows;
  for (const TakeEffort& t : takes) rows.insert(rows.end(), t.features.begin(), t.features.end());
  EffortStandardizer standardizer;
  const int count = static_cast<int>(takes.size());
  if (across_takes) {
    standardizer.compute(Span<const float>(rows), count, u);
  } else {
    standardizer.set(model.training_mean(), model.training_std());
  }
  standardizer.apply(Span<float>(rows), count);
  const std::string standardization = across_takes ? "across takes" : "training set";
  if (!across_takes && model.standardization() == EffortStandardization::kPerGroup &&
      !args.flag("--no-standardize") && !args.flag("--json")) {
    std::fprintf(stderr,
                 "labanseg effort: note: one take, standardised with the training set's statistics "
                 "(give several takes of one action to standardise across them)\n");
  }
  std::vector<float> scratch(model.scratch_size(1));
  for (int i = 0; i < count; ++i) {
    const Status s = model.evaluate(model.unshifted_index(),
                                    Span<const float>(rows.data() + static_cast<std::size_t>(i) * u,
                                                      static_cast<std::size_t>(u)),
                                    Span<float>(takes[static_cast<std::size_t>(i)].outputs),
                                    Span<float>(scratch));
    if (s != Status::kOk)
      throw InputError::in_file(model_path, std::string("evaluation: ") + status_message(s));
  }

  auto winner = [](const float* o) {
    int best = 0;
    for (int e = 1; e < kEffortElementCount; ++e) best = o[e] > o[best] ? e : best;
    return best;
  };
  auto confident = [](const float* o, int w) {
    float others = 0.f;
    for (int e = 0; e < kEffortElementCount; ++e) others += e == w ? 0.f : o[e];
    return o[w] > others;
  };

  if (args.flag("--json")) {
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const TakeEffort& t : takes) {
      nlohmann::ordered_json j;
      j["take"] = t.path;
      j["arm"] = limb_name(t.arm);
      j["start_frame"] = t.first_native;
      j["end_frame"] = t.last_native;
      j["start_s"] = (t.first_native - 1) / t.fps;
      j["end_s"] = (t.last_native - 1) / t.fps;
      j["standardization"] = standardization;
      j["model"] = model_path;
      nlohmann::ordered_json outputs = nlohmann::ordered_json::array();
      for (float o : t.outputs) outputs.push_back(o);
      j["outputs"] = outputs;
      nlohmann::ordered_json factors = nlohmann::ordered_json::object();
      for (int f = 0; f < kEffortFactorCount; ++f) {
        const EffortFactor factor = static_cast<EffortFactor>(f);
        const float* o = t.outputs + 3 * f;
        const int w = winner(o);
        nlohmann::ordered_json fj;
        for (int e = 0; e < kEffortElementCount; ++e) fj[effort_element_name(factor, e)] = o[e];
        fj["winner"] = effort_element_name(factor, w);
        fj["confident"] = confident(o, w);
        factors[effort_factor_name(factor)] = fj;
      }
      j["effort"] = factors;
      all.push_back(j);
    }
    std::printf("%s\n", all.dump(2).c_str());
    return 0;
  }
  std::printf("model %s (standardised: %s)\n", model_path.c_str(), standardization.c_str());
  for (const TakeEffort& t : takes) {
    std::printf("take %s  arm %s  frames %d-%d (%.2f-%.2f s)\n", t.path.c_str(), limb_name(t.arm),
                t.first_native, t.last_native, (t.first_native - 1) / t.fps,
                (t.last_native - 1) / t.fps);
    for (int f = 0; f < kEffortFactorCount; ++f) {
      const EffortFactor factor = static_cast<EffortFactor>(f);
      const float* o = t.outputs + 3 * f;
      const int w = winner(o);
      std::printf("  %-7s", effort_factor_name(factor));
      for (int e = 0; e < kEffortElementCount; ++e) {
        std::printf("  %-9s %.3f", effort_element_name(factor, e), o[e]);
      }
      std::printf("   -> %s%s\n", effort_element_name(factor, w),
                  confident(o, w) ? "" : " (not confident)");
    }
  }
  return 0;
}

}  // namespace labanseg::cli
