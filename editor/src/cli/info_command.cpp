// `labanseg info TAKE [--json] [--asf FILE.asf] [--take NAME] [--roles FILE.json]`: what a take
// holds and whether the method can read it; every role with the joint(s) taken for it and where
// it came from (detected, or the roles file); for a file of animations (FBX stacks, glTF),
// each with its length and which one was read (--take NAME chooses).
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli_args.h"
#include "commands.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/io/take_roles.h"

namespace labanseg::cli {

int run_info(int argc, char** argv) {
  const Args args(argc, argv, 2, {"--json"});
  args.allow_only({"--json", "--asf", "--take", "--roles"});
  if (args.positional().size() != 1) throw UsageError{"expected one TAKE file"};
  LoadOptions options;
  options.asf_path = args.value("--asf");
  options.animation = args.value("--take");
  const Take take = load_take(args.positional()[0], options);
  const std::string roles_path = args.value("--roles");
  RoleSources sources;
  const RoleMap roles = take_roles(take, roles_path, &sources);

  int unfilled = 0;
  for (const Gap& g : take.gaps) unfilled += g.filled ? 0 : 1;

  if (args.flag("--json")) {
    nlohmann::json j;
    j["take"] = take.source;
    j["format"] = format_name(take.format);
    j["frames"] = take.frame_count;
    j["fps"] = take.fps;
    j["duration_s"] = take.duration_s();
    nlohmann::json joints = nlohmann::json::array();
    for (const Joint& joint : take.skeleton.joints) {
      const std::string parent =
          joint.parent < 0 ? "" : take.skeleton.joints[static_cast<std::size_t>(joint.parent)].name;
      joints.push_back({{"name", joint.name}, {"parent", parent}, {"channels", joint.channels.size()}});
    }
    j["joints"] = joints;
    nlohmann::json role_json = nlohmann::json::object();
    for (int r = 0; r < kRoleCount; ++r) {
      nlohmann::json names = nlohmann::json::array();
      for (int k = 0; k < roles.count[r]; ++k) {
        names.push_back(take.skeleton.joints[static_cast<std::size_t>(roles.joint[r][k])].name);
      }
      role_json[role_name(static_cast<JointRole>(r))] = names;
    }
    j["roles"] = role_json;
    // Where each role came from: "roles file", "detected" or "missing".
    nlohmann::json source_json = nlohmann::json::object();
    for (int r = 0; r < kRoleCount; ++r) {
      source_json[role_name(static_cast<JointRole>(r))] =
          role_source_name(sources[static_cast<std::size_t>(r)]);
    }
    j["role_sources"] = source_json;
    j["roles_file"] = roles_path;
    j["required_roles_found"] = roles.has_required();
    j["legs_found"] = roles.has_legs();
    nlohmann::json gaps = nlohmann::json::array();
    for (const Gap& g : take.gaps) {
      gaps.push_back({{"joint", take.skeleton.joints[static_cast<std::size_t>(g.joint)].name},
                      {"first_frame", g.first + 1}, {"last_frame", g.last + 1}, {"filled", g.filled}});
    }
    j["gaps"] = gaps;
    nlohmann::json animations = nlohmann::json::array();
    for (const TakeAnimation& a : take.animations) {
      animations.push_back(
          {{"name", a.name}, {"duration_s", a.duration_s}, {"selected", a.selected}});
    }
    j["animations"] = animations;
    j["notes"] = take.notes;
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }

  std::printf("take      %s\n", take.source.c_str());
  std::printf("format    %s\n", format_name(take.format));
  std::printf("frames    %d at %.3f fps (%.3f s)\n", take.frame_count, take.fps, take.duration_s());
  std::printf("joints    %d:", take.skeleton.joint_count());
  for (const Joint& joint : take.skeleton.joints) std::printf(" %s", joint.name.c_str());
  // One role per line: the joint(s) taken for it, and "(from roles file)" when not detected.
  std::printf("\nroles     ");
  for (int r = 0; r < kRoleCount; ++r) {
    std::printf("%s%s\n", r == 0 ? "" : "          ",
                describe_role(take.skeleton, roles, static_cast<JointRole>(r),
                              sources[static_cast<std::size_t>(r)])
                    .c_str());
  }
  if (!roles_path.empty()) std::printf("          roles file %s\n", roles_path.c_str());
  std::printf("          required roles %s, legs %s\n", roles.has_required() ? "found" : "MISSING",
              roles.has_legs() ? "found" : "not found");
  std::printf("gaps      %zu (%d left unfilled)\n", take.gaps.size(), unfilled);
  for (const Gap& g : take.gaps) {
    std::printf("          %s frames %d-%d%s\n",
                take.skeleton.joints[static_cast<std::size_t>(g.joint)].name.c_str(), g.first + 1,
                g.last + 1, g.filled ? " (interpolated)" : "");
  }
  for (std::size_t a = 0; a < take.animations.size(); ++a) {
    const TakeAnimation& anim = take.animations[a];
    std::printf("%s'%s' %.3f s%s\n", a == 0 ? "takes     " : "          ", anim.name.c_str(),
                anim.duration_s, anim.selected ? " (read; --take NAME chooses)" : "");
  }
  for (const std::string& note : take.notes) std::printf("note      %s\n", note.c_str());
  return 0;
}

}  // namespace labanseg::cli
