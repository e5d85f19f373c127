// Which .asf an .amc opens with when none is given (take_loader.h, LoadOptions::asf_path): the
// one whose name the .amc's name starts with, so that a folder holding several subjects' takes
// (a library, a batch) opens each with its own skeleton.
#include <filesystem>

#include <doctest/doctest.h>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "test_data.h"

namespace fs = std::filesystem;
using namespace labanseg;

TEST_CASE("an .amc opens with the .asf its name starts with, among several subjects' skeletons") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const fs::path dir = test::scratch_dir("asf_pairing");
  fs::copy_file(test::data_path("cmu86/86.asf"), dir / "86.asf");
  fs::copy_file(test::data_path("cmu86/86_01.amc"), dir / "86_01.amc");
  fs::copy_file(test::data_path("hdm05/HDM_dg.asf"), dir / "HDM_dg.asf");
  fs::copy_file(test::data_path("hdm05/HDM_dg_06-03_03_120.amc"), dir / "HDM_dg_06-03_03_120.amc");
  const Take cmu = load_take((dir / "86_01.amc").string());
  const Take hdm = load_take((dir / "HDM_dg_06-03_03_120.amc").string());
  CHECK(cmu.frame_count == 4579);
  CHECK(hdm.frame_count == 202);
  // Each took its own skeleton: the same as naming it.
  LoadOptions explicit_asf;
  explicit_asf.asf_path = (dir / "86.asf").string();
  const Take cmu_explicit = load_take((dir / "86_01.amc").string(), explicit_asf);
  CHECK(cmu.skeleton.joints.size() == cmu_explicit.skeleton.joints.size());

  // "8.asf" is a prefix of "86_01" only up to a digit, not a separator: not taken.
  fs::copy_file(test::data_path("cmu86/86.asf"), dir / "8.asf");
  CHECK(load_take((dir / "86_01.amc").string()).frame_count == 4579);

  // No name matches and several skeletons: the user must choose.
  fs::copy_file(test::data_path("cmu86/86_01.amc"), dir / "walk.amc");
  CHECK_THROWS_WITH_AS(load_take((dir / "walk.amc").string()), doctest::Contains("choose one with --asf"), InputError);
}
