// HDM05 cross-check: the same performance as ASF/AMC (joint centres from the skeleton fit)
// and as C3D (44 skin markers), read by two independent loaders, must agree on units, on
// which way is up, on where the floor is and on the motion.
//
// The check: both takes are converted to Y-up metres by their own loaders. Their world
// origins and headings may differ, so ONE horizontal rigid transform (a yaw about +Y and a
// horizontal translation, no scale, no vertical shift) is fitted by least squares to six
// joint/marker correspondences over all 202 frames (root~waist markers, lowerneck~CLAV+C7,
// wrists~wrist-bar midpoints, feet~ankle markers). Then, on every frame:
//   - each joint lies within a few centimetres of its markers (markers sit on the skin, joint
//     centres inside the body: the bounds below are those offsets, measured, plus margin);
//   - the feet joints and ankle markers are at the same height (floor at the same place);
//   - each joint-to-marker distance stays nearly constant over the take (same timing, same
//     scale: a unit or frame-offset error would make it swing);
//   - the wrist-to-wrist distance (needs no alignment) agrees;
//   - the pelvis displacement over 0.1 s agrees, and the pelvis path lengths agree within 2 %.
// The fitted yaw is a multiple of 90 degrees (the AMC world is the lab frame turned about the
// vertical; measured: -90.00), so neither loader adds a stray rotation.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "labanseg/authoring/io/asf_amc_loader.h"
#include "labanseg/authoring/io/c3d_loader.h"
#include "labanseg/authoring/io/take_roles.h"
#include "test_data.h"

using namespace labanseg;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Correspondence {
  const char* joint;
  std::vector<const char*> markers;  // their mean stands for the joint
  double max_offset_m;               // bound on |joint - markers| per frame
  double max_swing_m;                // bound on max - min of that distance over the take
};

struct Pair {
  std::vector<Eigen::Vector3d> joint;   // per frame, ASF/AMC world
  std::vector<Eigen::Vector3d> marker;  // per frame, C3D world
};

}  // namespace

TEST_CASE("HDM05: ASF/AMC and C3D of the same take agree on units, up, floor and motion") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const std::string dir = test::data_path("hdm05/");
  const Take amc = load_asf_amc(dir + "HDM_dg.asf", dir + "HDM_dg_06-03_03_120.amc");
  const Take c3d = load_c3d(dir + "HDM_dg_06-03_03_120.c3d");
  REQUIRE(amc.frame_count == 202);
  REQUIRE(c3d.frame_count == 202);
  CHECK(amc.fps == c3d.fps);
  CHECK(take_roles(c3d).has_required());
  CHECK(take_roles(amc).has_required());
  const int frames = amc.frame_count;
  const WorldTracks wa = forward_kinematics(amc);
  const WorldTracks wc = forward_kinematics(c3d);

  // Joint-to-marker distances measured on this take after the fit (min .. max over frames):
  // root 3.2 .. 4.3 cm, lowerneck 8.4 .. 11.0, lwrist 4.8 .. 8.2, rwrist 4.2 .. 7.9,
  // lfoot 5.7 .. 6.2, rfoot 5.6 .. 6.3. The bounds add about 2 cm.
  const std::vector<Correspondence> table = {
      {"root", {"LFWT", "RFWT", "LBWT", "RBWT"}, 0.065, 0.025},
      {"lowerneck", {"CLAV", "C7"}, 0.13, 0.04},
      {"lwrist", {"LWRA", "LWRB"}, 0.10, 0.05},
      {"rwrist", {"RWRA", "RWRB"}, 0.10, 0.05},
      {"lfoot", {"LANK"}, 0.085, 0.02},
      {"rfoot", {"RANK"}, 0.085, 0.02},
  };
  std::vector<Pair> pairs;
  for (const Correspondence& c : table) {
    const int j = amc.skeleton.find(c.joint);
    REQUIRE_MESSAGE(j >= 0, "no ASF joint " << c.joint);
    Pair p;
    for (int f = 0; f < frames; ++f) {
      p.joint.push_back(wa.position_at(f, j));
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const char* m : c.markers) {
        const int k = c3d.skeleton.find(std::string("Daniel:") + m);
        REQUIRE_MESSAGE(k >= 0, "no C3D marker " << m);
        REQUIRE(c3d.is_present(f, k));
        sum += wc.position_at(f, k);
      }
      p.marker.push_back(sum / static_cast<double>(c.markers.size()));
    }
    pairs.push_back(std::move(p));
  }

  // Least-squares yaw + horizontal translation mapping ASF/AMC (x, z) onto C3D (x, z).
  Eigen::Vector2d mean_a = Eigen::Vector2d::Zero(), mean_c = Eigen::Vector2d::Zero();
  const auto xz = [](const Eigen::Vector3d& v) { return Eigen::Vector2d(v.x(), v.z()); };
  double n = 0;
  for (const Pair& p : pairs) {
    for (int f = 0; f < frames; ++f) {
      mean_a += xz(p.joint[f]);
      mean_c += xz(p.marker[f]);
      n += 1;
    }
  }
  mean_a /= n;
  mean_c /= n;
  double dot = 0, cross = 0;
  for (const Pair& p : pairs) {
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector2d a = xz(p.joint[f]) - mean_a, c = xz(p.marker[f]) - mean_c;
      dot += a.dot(c);
      cross += a.x() * c.y() - a.y() * c.x();
    }
  }
  const double yaw = std::atan2(cross, dot);
  const Eigen::Rotation2Dd turn(yaw);
  const auto align = [&](const Eigen::Vector3d& v) {
    const Eigen::Vector2d h = turn * (xz(v) - mean_a) + mean_c;
    return Eigen::Vector3d(h.x(), v.y(), h.y());
  };
  const double yaw_deg = yaw * 180.0 / kPi;
  MESSAGE("fitted yaw from ASF/AMC to C3D: " << yaw_deg << " degrees");
  const double quarter = yaw_deg / 90.0;
  CHECK(std::abs(quarter - std::round(quarter)) * 90.0 < 0.5);

  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Correspondence& c = table[i];
    double worst = 0, lo = 1e9, hi = 0, worst_dy = 0;
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector3d e = align(pairs[i].joint[f]) - pairs[i].marker[f];
      worst = std::max(worst, e.norm());
      lo = std::min(lo, e.norm());
      hi = std::max(hi, e.norm());
      worst_dy = std::max(worst_dy, std::abs(e.y()));
    }
    const std::string joint = c.joint;
    CAPTURE(joint);
    MESSAGE(joint << ": joint-marker distance " << lo << " .. " << hi << " m, max |dy| "
                  << worst_dy);
    CHECK(worst < c.max_offset_m);
    CHECK(hi - lo < c.max_swing_m);
    if (joint.find("foot") != std::string::npos) {
      CHECK(worst_dy < 0.02);  // measured 0.6 / 1.0 cm: same floor, same vertical units
    }
  }

  // Wrist-to-wrist distance per frame: no alignment needed.
  double wrist_diff = 0;
  for (int f = 0; f < frames; ++f) {
    const double a = (pairs[2].joint[f] - pairs[3].joint[f]).norm();
    const double c = (pairs[2].marker[f] - pairs[3].marker[f]).norm();
    wrist_diff = std::max(wrist_diff, std::abs(a - c));
  }
  MESSAGE("max wrist-to-wrist difference " << wrist_diff << " m");
  CHECK(wrist_diff < 0.09);  // measured 0.073

  // Pelvis motion: displacement over 12 frames (0.1 s) and total path length.
  double disp_diff = 0, path_a = 0, path_c = 0, max_disp = 0;
  const Pair& pelvis = pairs[0];
  for (int f = 0; f + 12 < frames; ++f) {
    const Eigen::Vector3d da = align(pelvis.joint[f + 12]) - align(pelvis.joint[f]);
    const Eigen::Vector3d dc = pelvis.marker[f + 12] - pelvis.marker[f];
    disp_diff = std::max(disp_diff, (da - dc).norm());
    max_disp = std::max(max_disp, dc.norm());
  }
  for (int f = 1; f < frames; ++f) {
    path_a += (pelvis.joint[f] - pelvis.joint[f - 1]).norm();
    path_c += (pelvis.marker[f] - pelvis.marker[f - 1]).norm();
  }
  MESSAGE("pelvis: 0.1 s displacement differs by at most "
          << disp_diff << " m (largest " << max_disp << " m); path " << path_a << " m (ASF/AMC) vs "
          << path_c << " m (C3D)");
  CHECK(max_disp > 0.2);     // the performer moves: the check is not vacuous
  CHECK(disp_diff < 0.035);  // measured 0.021
  CHECK(std::abs(path_a / path_c - 1.0) < 0.02);
}
