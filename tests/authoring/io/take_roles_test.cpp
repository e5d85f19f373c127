#include "labanseg/authoring/io/take_roles.h"

#include <doctest/doctest.h>

#include <fstream>

#include "labanseg/authoring/io/input_error.h"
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
}
