// `labanseg export TAKE --segments FILE.json [--accept all|non-overlapping|ID,...] [--names FILE]
//   [--state-machine IN.json | --states clips|types [--order sequence|random]] [--sidecar OUT.json]
//   [--asf FILE.asf] [--take NAME] --out FILE.glb`:
// the accepted segments of a take as glTF clips with their state machine (docs/export.md);
// `--states types` makes one state per motion type of the segments file, its clips the variations.
// Everything is read and checked before anything is written; each output is written
// atomically, so an existing file is either replaced whole or left as it was.
#include <cstdio>
#include <filesystem>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/export/gltf_writer.h"
#include "labanseg/authoring/export/state_machine.h"
#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/segmentation/segments_file.h"

namespace labanseg::cli {

int run_export(int argc, char** argv) {
  const Args args(argc, argv, 2, {});
  args.allow_only(
      {"--segments", "--accept", "--names", "--state-machine", "--states", "--order", "--sidecar", "--asf",
       "--take", "--out"});
  if (args.positional().size() != 1) throw UsageError{"expected one TAKE file"};
  if (!args.has("--segments")) throw UsageError{"--segments FILE.json is required"};
  const std::string out = args.value("--out");
  if (out.empty()) throw UsageError{"--out FILE.glb is required"};
  if (std::filesystem::path(out).extension() != ".glb")
    throw UsageError{"--out must name a .glb file"};
  const std::string sidecar = args.value("--sidecar");
  if (args.has("--sidecar") && sidecar.empty()) throw UsageError{"--sidecar needs a file name"};
  if (!sidecar.empty() && std::filesystem::path(sidecar) == std::filesystem::path(out)) {
    throw UsageError{"--sidecar and --out name the same file"};
  }

  const std::string states = args.value("--states", "clips");
  if (states != "clips" && states != "types") throw UsageError{"--states is clips or types"};
  VariationOrder order = VariationOrder::kSequence;
  if (!variation_order_from_name(args.value("--order", "sequence"), order)) {
    throw UsageError{"--order is sequence or random"};
  }
  if (args.has("--state-machine") && (args.has("--states") || args.has("--order"))) {
    throw UsageError{"--state-machine gives the states: --states and --order do not apply"};
  }

  const ClipSelection selection = parse_clip_selection(args.value("--accept", "all"), "--accept");
  LoadOptions load;
  load.asf_path = args.value("--asf");
  load.animation = args.value("--take");
  const Take take = load_take(args.positional()[0], load);
  const std::string segments_path = args.value("--segments");
  const SegmentsFile segments = read_segments_file(segments_path);
  const std::string names_path = args.value("--names");
  const std::map<int, std::string> names =
      names_path.empty() ? std::map<int, std::string>{} : read_clip_names(names_path);
  const std::vector<ExportClip> clips =
      clips_from_segments(take, segments, segments_path, selection, names, names_path);

  StateMachine machine;
  if (args.has("--state-machine")) {
    const std::string path = args.value("--state-machine");
    machine = state_machine_from_json(read_file_bytes(path, std::size_t(64) << 20), path);
    validate_state_machine(machine, static_cast<int>(clips.size()), path);
  } else {
    std::vector<std::string> clip_names;
    for (const ExportClip& clip : clips) clip_names.push_back(clip.name);
    machine = default_state_machine(clip_names);
    if (states == "types") {
      std::map<int, VariationOrder> orders;
      for (const int type : clip_types(clips)) orders[type] = order;
      machine = group_states_by_type(machine, clip_types(clips), {}, orders);
    }
  }

  const std::string glb = build_glb(take, clips, machine);
  write_file_atomically(out, glb);
  if (!sidecar.empty()) write_file_atomically(sidecar, state_machine_to_json(machine));

  std::printf("wrote %s: %zu clips, %d joints, %zu bytes%s%s\n", out.c_str(), clips.size(),
              take.skeleton.joint_count(), glb.size(), sidecar.empty() ? "" : "; state machine in ",
              sidecar.c_str());
  std::printf("%-3s %-24s %8s %8s %8s  %s\n", "#", "animation", "segment", "start_fr", "end_fr",
              "duration_s");
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const ExportClip& clip = clips[c];
    std::printf("%-3zu %-24s %8d %8d %8d  %.3f\n", c, clip.name.c_str(), clip.segment_id,
                clip.start_frame, clip.end_frame, (clip.end_frame - clip.start_frame) / take.fps);
  }
  return 0;
}

}  // namespace labanseg::cli
