#include "bench_cases.h"
#include "bench_stream.h"
#include "commands.h"

#include "labanseg/authoring/io/input_error.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <thread>
#include <vector>

#include "effort_model_path.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/effort/synthetic_effort_model.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/limb_signals.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"

namespace labanseg::cli {
namespace {

// Median wall time in milliseconds of `runs` calls of `work`.
double median_ms(int runs, const std::function<void()>& work) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    work();
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void print_case(const char* name, double figure, const char* unit, double target) {
  std::printf("%-44s %10.3f %-3s target <= %8.3f %-3s ratio %.3f\n", name, figure, unit, target,
              unit, figure / target);
}

std::string sample_take_path() {
  const std::string relative = "assets/takes/sample.bvh";
  if (std::filesystem::exists(relative)) return relative;
#ifdef LABANSEG_SOURCE_DIR
  return std::string(LABANSEG_SOURCE_DIR) + "/" + relative;
#else
  return relative;
#endif
}

// Dense heatmap and pruned segmentation of one arm of a take cut to 979 frames at 30 Hz: with
// segments 20-100 frames long that is the paper's 74,520 candidate segments (paper 4.2: > 3 h
// dense, 20.2 s pruned with 63 candidate boundaries).
void bench_segmentation(const std::function<bool(const char*)>& wanted) {
  std::string which;
  const EffortModel model = bench_effort_model(which);
  const Take take = load_take(sample_take_path());
  const BodyTracks tracks = make_body_tracks(take, take_roles(take));
  std::vector<LimbFrame> frames = limb_frames(tracks, Limb::kRightArm);
  constexpr std::size_t kFrames = 979;
  if (frames.size() > kFrames) frames.resize(kFrames);
  std::printf("(model: %s; take: %zu frames of %s)\n", which.c_str(), frames.size(), sample_take_path().c_str());
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  if (wanted("dense_heatmap")) {
    LmaOptions options;
    options.search = SearchMode::kDense;
    options.threads = static_cast<int>(threads);
    std::size_t candidates = 0;
    const double ms = median_ms(3, [&] { candidates = analyse_limb_lma(model, frames, Limb::kRightArm, options).candidates.size(); });
    std::printf("  dense: %zu segments x %d classifiers x 4 nets on %u threads (paper: > 3 h)\n", candidates,
                model.shift_count(), threads);
    print_case("dense_heatmap (74,520 segments)", ms, "ms", 1000.0);
  }
  if (wanted("pruned_segmentation")) {
    LmaOptions options;
    options.search = SearchMode::kPruned;
    // The target is on 2 cores: 2 threads (fewer on a 1-core machine).
    const int pruned_threads = static_cast<int>(std::min(2u, threads));
    options.threads = pruned_threads;
    std::size_t boundaries = 0, candidates = 0;
    const double ms = median_ms(7, [&] {
      const LmaLimbAnalysis a = analyse_limb_lma(model, frames, Limb::kRightArm, options);
      boundaries = a.candidate_frames.size();
      candidates = a.candidates.size();
    });
    std::printf("  pruned: %zu candidate boundaries, %zu candidate segments, %d thread(s) (paper: 63 boundaries, 20.2 s)\n",
                boundaries, candidates, pruned_threads);
    print_case("pruned_segmentation (one arm)", ms, "ms", 20.0);
  }
}

}  // namespace

EffortModel bench_effort_model(std::string& which) {
  try {
    const std::string path = effort_model_path("");
    which = path;
    return read_effort_model_file(path);
  } catch (const InputError&) {
    which = "synthetic model with the paper's sizes (no trained model found)";
    return load_synthetic_effort_model(SyntheticModelShape{});
  }
}

std::string default_bench_data_dir() {
#ifdef LABANSEG_DEFAULT_DATA_DIR
  if (std::filesystem::is_directory(LABANSEG_DEFAULT_DATA_DIR)) return LABANSEG_DEFAULT_DATA_DIR;
#endif
  return "../shared/data";
}

int run_bench_cases(const std::string& only, const std::string& data_dir) {
  auto wanted = [&](const char* name) { return only.empty() || std::string(name).find(only) != std::string::npos; };
  std::printf("%-44s %14s %22s %s\n", "case", "figure (median)", "target", "ratio");

  const std::string amc = data_dir + "/cmu86/86_01.amc";
  if (wanted("load_fk_86_01") && std::filesystem::exists(amc)) {
    const double ms = median_ms(7, [&] {
      const Take take = load_take(amc);
      const WorldTracks world = forward_kinematics(take);
      if (world.position.empty()) std::printf("(empty)\n");
    });
    print_case("load_fk_86_01 (ASF/AMC 3.5 MB, 4579 frames)", ms, "ms", 100.0);
  } else if (wanted("load_fk_86_01")) {
    std::printf("load_fk_86_01: skipped, no %s\n", amc.c_str());
  }
  if (wanted("dense_heatmap") || wanted("pruned_segmentation")) bench_segmentation(wanted);
  bench_stream(wanted, data_dir);  // stream_push_*, stream_characters (bench_stream.cpp)
  // Minutes long, so only when named: `labanseg bench --only effort_train`.
  if (only == "effort_train") {
    const double seconds = bench_effort_training(data_dir);
    if (seconds < 0) {
      std::printf("effort_train: skipped, no %s/perform-effort\n", data_dir.c_str());
    } else {
      print_case("effort_train (default labanseg train, 2 thr)", seconds, "s", 600.0);
    }
  }
  return 0;
}

}  // namespace labanseg::cli
