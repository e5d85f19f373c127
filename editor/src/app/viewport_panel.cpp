// The 3D viewport: the skeleton at the playhead (arms and legs coloured by side), the ground
// grid, hand trails over the selected span, and an orbit/pan/zoom camera that can frame and
// follow the character.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "panel_common.h"
#include "skeleton_renderer.h"

namespace labanseg {
namespace {

enum class Side : std::uint8_t { kCentre, kLeftArm, kRightArm, kLeftLeg, kRightLeg };

// What the viewport derives once per take.
struct TakeCache {
  const LoadedTake* take = nullptr;  // with the path and sizes, so a new take at a reused
  std::string path;                  // address is not mistaken for the old one
  int frames = 0, joints = 0;
  std::vector<Side> side;  // per joint
  float ground_y = 0.f;    // lowest joint height over the take (metres)
  float scale_m = 1.f;     // body size: a bone radius reference
};

int role_joint(const RoleMap& roles, JointRole r) {
  const int i = static_cast<int>(r);
  return roles.count[i] > 0 ? roles.joint[i][0] : -1;
}

bool is_descendant(const Skeleton& s, int j, int ancestor) {
  for (int k = j; k >= 0; k = s.joints[static_cast<std::size_t>(k)].parent) {
    if (k == ancestor) return true;
  }
  return false;
}

int common_ancestor(const Skeleton& s, int a, int b) {
  for (int k = a; k >= 0; k = s.joints[static_cast<std::size_t>(k)].parent) {
    if (is_descendant(s, b, k)) return k;
  }
  return -1;
}

// Marks `root_of_side` (a shoulder or hip), its descendants and its ancestors below the
// common ancestor with the other side's joint.
void mark_side(const Skeleton& s, int joint, int other, Side side, std::vector<Side>& out) {
  if (joint < 0) return;
  for (int j = 0; j < s.joint_count(); ++j) {
    if (is_descendant(s, j, joint)) out[static_cast<std::size_t>(j)] = side;
  }
  const int stop = other >= 0 ? common_ancestor(s, joint, other) : -1;
  for (int k = s.joints[static_cast<std::size_t>(joint)].parent; k >= 0 && k != stop;
       k = s.joints[static_cast<std::size_t>(k)].parent) {
    out[static_cast<std::size_t>(k)] = side;
  }
}

const TakeCache& take_cache(const LoadedTake& take) {
  static TakeCache cache;
  if (cache.take == &take && cache.path == take.path && cache.frames == take.native_frame_count() &&
      cache.joints == take.take.skeleton.joint_count()) {
    return cache;
  }
  cache = TakeCache{};
  cache.take = &take;
  cache.path = take.path;
  cache.frames = take.native_frame_count();
  cache.joints = take.take.skeleton.joint_count();
  const Skeleton& s = take.take.skeleton;
  const RoleMap& r = take.roles;
  cache.side.assign(static_cast<std::size_t>(s.joint_count()), Side::kCentre);
  mark_side(s, role_joint(r, JointRole::kLeftHip), role_joint(r, JointRole::kRightHip), Side::kLeftLeg, cache.side);
  mark_side(s, role_joint(r, JointRole::kRightHip), role_joint(r, JointRole::kLeftHip), Side::kRightLeg, cache.side);
  mark_side(s, role_joint(r, JointRole::kLeftShoulder), role_joint(r, JointRole::kRightShoulder), Side::kLeftArm,
            cache.side);
  mark_side(s, role_joint(r, JointRole::kRightShoulder), role_joint(r, JointRole::kLeftShoulder), Side::kRightArm,
            cache.side);
  float lo = 1e9f;
  for (const Eigen::Vector3d& p : take.world.position) lo = std::min(lo, static_cast<float>(p.y()));
  cache.ground_y = lo < 1e8f ? lo : 0.f;
  cache.scale_m = take.tracks.body_scale_m > 0.f ? take.tracks.body_scale_m / 0.3f : 1.f;
  return cache;
}

glm::vec3 side_colour(Side s) {
  switch (s) {
    case Side::kLeftArm: return {0.29f, 0.56f, 0.89f};
    case Side::kRightArm: return {0.91f, 0.38f, 0.24f};
    case Side::kLeftLeg: return {0.45f, 0.62f, 0.80f};
    case Side::kRightLeg: return {0.80f, 0.52f, 0.44f};
    case Side::kCentre: break;
  }
  return {0.80f, 0.80f, 0.78f};
}

glm::vec3 to_glm(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

glm::vec3 role_position(const LoadedTake& take, JointRole role, int frame) {
  const int r = static_cast<int>(role);
  glm::vec3 sum(0.f);
  const int n = take.roles.count[r];
  for (int k = 0; k < n; ++k) sum += to_glm(take.world.position_at(frame, take.roles.joint[r][k]));
  return n > 0 ? sum / static_cast<float>(n) : sum;
}

glm::vec3 eye_of(const OrbitCamera& c) {
  const float yaw = glm::radians(c.yaw_deg), pitch = glm::radians(c.pitch_deg);
  const glm::vec3 t(c.target[0], c.target[1], c.target[2]);
  return t + c.distance_m * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                      std::cos(pitch) * std::cos(yaw));
}

void frame_character(const LoadedTake& take, int frame, OrbitCamera& cam) {
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (int j = 0; j < take.world.joint_count; ++j) {
    const glm::vec3 p = to_glm(take.world.position_at(frame, j));
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  if (lo.x > hi.x) return;
  const glm::vec3 c = 0.5f * (lo + hi);
  const float radius = std::max(0.9f, 0.5f * glm::length(hi - lo));
  cam.target = {c.x, c.y, c.z};
  cam.distance_m = radius / std::sin(glm::radians(cam.fov_deg) * 0.5f) * 1.05f;
}

}  // namespace

void draw_viewport_panel(EditorDocument& doc, EditorUiState& ui) {
  using namespace panels;
  if (!begin_panel(kViewportWindow, ui, 0.f, 0.f, 0.45f, 0.6f)) {
    ImGui::End();
    return;
  }
  const LoadedTake* take = doc.take();
  if (take == nullptr) {
    empty_message("No take open.\n\nFile > Open take (BVH, ASF/AMC, C3D, glTF, FBX), drop a file on the window, "
                  "or start with `labanseg-editor TAKE`.");
    ImGui::End();
    return;
  }
  const TakeCache& cache = take_cache(*take);
  const int frame = std::clamp(static_cast<int>(std::lround(ui.playhead_s * take->native_fps())), 0,
                               take->native_frame_count() - 1);

  // Toolbar.
  const std::string name = std::filesystem::path(take->path).filename().string();
  ImGui::Text("%s", name.c_str());
  ImGui::SameLine();
  ImGui::PushStyleColor(ImGuiCol_Text, kMutedText);
  ImGui::Text("%s  %.0f fps  %d joints", format_name(take->take.format), take->native_fps(),
              take->take.skeleton.joint_count());
  ImGui::PopStyleColor();
  const float right = ImGui::GetWindowContentRegionMax().x;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 8.f, right - 215.f));
  if (ImGui::SmallButton("Frame (F)")) ui.frame_character = true;
  ImGui::SameLine();
  ImGui::Checkbox("Follow", &ui.follow_character);
  ImGui::SameLine();
  ImGui::Checkbox("Trails", &ui.show_trails);

  const ImVec2 size = ImGui::GetContentRegionAvail();
  const int w = std::max(1, static_cast<int>(size.x)), h = std::max(1, static_cast<int>(size.y));
  if (ui.frame_character) {
    frame_character(*take, frame, ui.camera);
    ui.frame_character = false;
  }
  if (ui.follow_character) {
    const glm::vec3 pelvis = role_position(*take, JointRole::kPelvis, frame);
    ui.camera.target[0] = pelvis.x;
    ui.camera.target[2] = pelvis.z;
  }

  // Interaction.
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##viewport", ImVec2(static_cast<float>(w), static_cast<float>(h)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  anchor_last_item(ui, "viewport_image");
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive()) {
    const ImVec2 d = io.MouseDelta;
    const bool pan = ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle) ||
                     io.KeyShift;
    if (pan) {
      const glm::vec3 eye = eye_of(ui.camera);
      const glm::vec3 t(ui.camera.target[0], ui.camera.target[1], ui.camera.target[2]);
      const glm::vec3 fwd = glm::normalize(t - eye);
      const glm::vec3 r = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0)));
      const glm::vec3 u = glm::cross(r, fwd);
      const float k = ui.camera.distance_m * 0.0016f;
      const glm::vec3 nt = t - r * d.x * k + u * d.y * k;
      ui.camera.target = {nt.x, nt.y, nt.z};
      if (d.x != 0.f || d.y != 0.f) ui.follow_character = false;
    } else {
      ui.camera.yaw_deg -= d.x * 0.35f;
      ui.camera.pitch_deg = std::clamp(ui.camera.pitch_deg + d.y * 0.35f, -10.f, 85.f);
    }
  }
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0.f) {
      ui.camera.distance_m = std::clamp(ui.camera.distance_m * std::pow(0.88f, io.MouseWheel), 0.3f, 80.f);
    }
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) ui.frame_character = true;
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (ui.renderer == nullptr) {
    dl->AddRectFilled(origin, ImVec2(origin.x + static_cast<float>(w), origin.y + static_cast<float>(h)),
                      IM_COL32(30, 31, 35, 255));
    ImGui::SetCursorScreenPos(ImVec2(origin.x + 10, origin.y + 10));
    ImGui::TextDisabled("No 3D renderer in this host (needs OpenGL 3.3).");
    ImGui::End();
    return;
  }

  // Scene.
  ViewportScene scene;
  scene.eye = eye_of(ui.camera);
  const glm::vec3 target(ui.camera.target[0], ui.camera.target[1], ui.camera.target[2]);
  scene.view = glm::lookAt(scene.eye, target, glm::vec3(0, 1, 0));
  scene.projection = glm::perspective(glm::radians(ui.camera.fov_deg), static_cast<float>(w) / static_cast<float>(h),
                                      0.03f, 300.f);
  scene.grid_centre = glm::vec3(target.x, cache.ground_y, target.z);
  const Skeleton& sk = take->take.skeleton;
  const float bone_r = 0.045f * cache.scale_m, joint_r = 0.022f * cache.scale_m;
  for (int j = 0; j < sk.joint_count(); ++j) {
    const int p = sk.joints[static_cast<std::size_t>(j)].parent;
    const Side sj = cache.side[static_cast<std::size_t>(j)];
    if (take->take.is_present(frame, j)) {
      scene.balls.push_back({to_glm(take->world.position_at(frame, j)), side_colour(sj) * 0.85f, joint_r});
    }
    if (p < 0 || !take->take.is_present(frame, p) || !take->take.is_present(frame, j)) continue;
    const Side sp = cache.side[static_cast<std::size_t>(p)];
    const Side s = sp == sj ? sj : Side::kCentre;
    scene.bones.push_back({to_glm(take->world.position_at(frame, p)), to_glm(take->world.position_at(frame, j)),
                           side_colour(s), bone_r});
  }
  // End effectors stand out a little.
  for (JointRole r : {JointRole::kLeftWrist, JointRole::kRightWrist}) {
    const bool left = r == JointRole::kLeftWrist;
    scene.balls.push_back({role_position(*take, r, frame), side_colour(left ? Side::kLeftArm : Side::kRightArm),
                           joint_r * 1.6f});
  }

  // Hand trails over the selected span: both hands, the selected limb's brighter, beads every
  // 1/15 s so their spacing shows the speed.
  const SelectedSpan sel = selected_span(doc, ui);
  if (ui.show_trails && sel.valid) {
    const int f0 = take->native_frame(sel.start30), f1 = take->native_frame(sel.end30);
    const int bead = std::max(1, static_cast<int>(std::lround(take->native_fps() / 15.0)));
    for (JointRole r : {JointRole::kRightWrist, JointRole::kLeftWrist}) {
      const bool left = r == JointRole::kLeftWrist;
      const bool highlighted = sel.limb.empty() || sel.limb == kRowMerged ||
                               sel.limb == (left ? kRowLeftArm : kRowRightArm);
      ViewportScene::Polyline line;
      const glm::vec3 c = side_colour(left ? Side::kLeftArm : Side::kRightArm);
      line.colour = glm::vec4(glm::mix(c, glm::vec3(1.f), 0.25f), highlighted ? 1.f : 0.3f);
      line.fade = 0.75f;
      for (int f = f0; f <= f1; ++f) {
        const glm::vec3 p = role_position(*take, r, f);
        line.points.push_back(p);
        if ((f - f0) % bead == 0 && highlighted) scene.balls.push_back({p, c * 1.1f, joint_r * 0.45f});
      }
      scene.lines.push_back(std::move(line));
    }
  }

  void* tex = ui.renderer->render_viewport(scene, w, h);
  if (tex != nullptr) {
    dl->AddImage(reinterpret_cast<ImTextureID>(tex), origin,
                 ImVec2(origin.x + static_cast<float>(w), origin.y + static_cast<float>(h)), ImVec2(0, 1),
                 ImVec2(1, 0));
  }
  // Overlay: time and frame, legend.
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.2f s   frame %d / %d", ui.playhead_s, frame + 1, take->native_frame_count());
  dl->AddText(ImVec2(origin.x + 10, origin.y + 8), IM_COL32(235, 235, 240, 255), buf);
  const float ly = origin.y + static_cast<float>(h) - 22.f;
  dl->AddCircleFilled(ImVec2(origin.x + 16, ly + 7), 5.f, kRightColour);
  dl->AddText(ImVec2(origin.x + 26, ly), IM_COL32(220, 220, 225, 255), "right");
  dl->AddCircleFilled(ImVec2(origin.x + 76, ly + 7), 5.f, kLeftColour);
  dl->AddText(ImVec2(origin.x + 86, ly), IM_COL32(220, 220, 225, 255), "left");
  ImGui::PushStyleColor(ImGuiCol_Text, kMutedText);
  const char* hint = "drag: orbit   right-drag: pan   wheel: zoom   double-click: frame";
  const ImVec2 hs = ImGui::CalcTextSize(hint);
  dl->AddText(ImVec2(origin.x + static_cast<float>(w) - hs.x - 10.f, ly), kMutedText, hint);
  ImGui::PopStyleColor();
  ImGui::End();
}

}  // namespace labanseg
