#include "labanseg/authoring/io/take_roles.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "test_data.h"

using namespace labanseg;

namespace {
Take tiny_take(const std::vector<std::string>& names) {
  Take take;
  take.source = "tiny";
  for (const std::string& n : names) take.skeleton.joints.push_back(Joint{n, -1, {}, {}, {}});
  take.fps = 30;
  take.frame_count = 1;
  take.local.resize(names.size());
  return take;
}
}  // namespace

TEST_CASE("a missing required role is an error naming the role and the joints seen") {
  const Take take = tiny_take({"Hips", "Spine2", "Head", "LeftArm", "LeftForeArm", "LeftHand"});
  const RoleMap roles = take_roles(take);
  try {
    require_roles(take, roles);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("right_shoulder") != std::string::npos);
    CHECK(what.find("right_wrist") != std::string::npos);
    CHECK(what.find("LeftForeArm") != std::string::npos);
    CHECK(what.find("left_wrist") == std::string::npos);
  }
}

TEST_CASE("a role-map file overrides detection and rejects unknown roles and joints") {
  const Take take = tiny_take({"Hips", "Spine2", "Head", "LeftArm", "LeftForeArm", "LeftHand",
                               "RightArm", "RightForeArm", "RightHand", "Prop"});
  const std::string dir = test::scratch_dir("role_map");
  {
    std::ofstream(dir + "/ok.json") << R"({"right_wrist": "Prop", "pelvis": ["Hips", "Spine2"]})";
    std::ofstream(dir + "/bad_role.json") << R"({"wrist": "Prop"})";
    std::ofstream(dir + "/bad_joint.json") << R"({"right_wrist": "Nope"})";
    std::ofstream(dir + "/not_json.json") << "right_wrist = Prop";
  }
  const RoleMap roles = take_roles(take, dir + "/ok.json");
  CHECK(roles.has_required());
  CHECK(roles.joint[int(JointRole::kRightWrist)][0] == 9);
  CHECK(roles.count[int(JointRole::kPelvis)] == 2);
  CHECK(describe_role(take.skeleton, roles, JointRole::kPelvis) == "pelvis=Hips+Spine2");
  CHECK_THROWS_WITH_AS(take_roles(take, dir + "/bad_role.json"), doctest::Contains("unknown role 'wrist'"), InputError);
  CHECK_THROWS_WITH_AS(take_roles(take, dir + "/bad_joint.json"), doctest::Contains("no joint named 'Nope'"), InputError);
  CHECK_THROWS_AS(take_roles(take, dir + "/not_json.json"), InputError);
  // Where each role came from; describe_role marks those of the file.
  RoleSources sources;
  take_roles(take, dir + "/ok.json", &sources);
  CHECK(sources[int(JointRole::kRightWrist)] == RoleSource::kRolesFile);
  CHECK(sources[int(JointRole::kLeftWrist)] == RoleSource::kDetected);
  CHECK(sources[int(JointRole::kLeftHip)] == RoleSource::kMissing);
  CHECK(describe_role(take.skeleton, roles, JointRole::kRightWrist, RoleSource::kRolesFile) ==
        "right_wrist=Prop (from roles file)");
  CHECK(std::string(role_source_name(RoleSource::kDetected)) == "detected");
}

TEST_CASE("missing roles with a roles file: one line naming the roles and the file") {
  const Take take = tiny_take({"a", "b", "c"});
  const std::string dir = test::scratch_dir("role_map_missing");
  std::ofstream(dir + "/some.json") << R"({"head": "a"})";
  const RoleMap roles = take_roles(take, dir + "/some.json");
  try {
    require_roles(take, roles, dir + "/some.json");
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("sternum, pelvis, left_shoulder") != std::string::npos);
    CHECK(what.find("head,") == std::string::npos);
    CHECK(what.find("roles file " + dir + "/some.json") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
}

TEST_CASE("every real take in the shared data: required roles and legs are detected") {
  LABANSEG_REQUIRE_SHARED_DATA();
  namespace fs = std::filesystem;
  std::vector<std::string> paths = {test::data_path("cmu86/86_01.amc"),
                                    test::data_path("cmu13/13_29.amc"),
                                    test::data_path("hdm05/HDM_dg_06-03_03_120.amc"),
                                    test::data_path("hdm05/HDM_dg_06-03_03_120.c3d")};
  std::size_t bvh = 0;
  for (const char* folder : {"perform-effort", "bandai1"}) {
    for (const auto& entry : fs::directory_iterator(test::data_path(folder))) {
      if (entry.path().extension() == ".bvh") paths.push_back(entry.path().string()), ++bvh;
    }
  }
  CHECK(bvh == 163 + 98);
  std::sort(paths.begin(), paths.end());
  for (const std::string& path : paths) {
    INFO(path);
    LoadOptions options;
    if (path.find("HDM_dg") != std::string::npos && path.find(".amc") != std::string::npos) {
      options.asf_path = test::data_path("hdm05/HDM_dg.asf");
    }
    const Take take = load_take(path, options);
    const RoleMap roles = take_roles(take);
    CHECK(roles.has_required());
    CHECK(roles.has_legs());
  }
  // The Bandai skeleton: the joint taken for each role.
  const Take take = load_take(test::data_path("bandai1/dataset-1_bow_normal_001.bvh"));
  const RoleMap roles = take_roles(take);
  std::string all;
  for (int r = 0; r < kRoleCount; ++r) {
    all += (r ? " " : "") + describe_role(take.skeleton, roles, JointRole(r));
  }
  CHECK(all ==
        "sternum=Chest head=Head pelvis=Hips left_shoulder=UpperArm_L left_elbow=LowerArm_L "
        "left_wrist=Hand_L right_shoulder=UpperArm_R right_elbow=LowerArm_R right_wrist=Hand_R "
        "left_hip=UpperLeg_L left_knee=LowerLeg_L left_ankle=Foot_L right_hip=UpperLeg_R "
        "right_knee=LowerLeg_R right_ankle=Foot_R");
}
