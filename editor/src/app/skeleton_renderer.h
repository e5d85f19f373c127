// The viewport's 3D scene and its OpenGL 3.3 core renderer (EditorRenderer): shaded bones
// (octahedra) and joints (spheres), a ground grid, hand trails as polylines, all into a 4x
// multisampled offscreen target resolved to a texture ImGui shows. Needs a current GL 3.3
// context with GL entry points from libGL (Mesa exports them; GL_GLEXT_PROTOTYPES).
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "labanseg/editor_panels.h"

namespace labanseg {

struct ViewportScene {
  glm::mat4 view{1.f}, projection{1.f};
  glm::vec3 eye{0.f};
  struct Bone {
    glm::vec3 a, b;   // parent joint -> child joint, metres
    glm::vec3 colour;
    float radius_m;   // widest half-width of the octahedron
  };
  struct Ball {
    glm::vec3 centre;
    glm::vec3 colour;
    float radius_m;
  };
  struct Polyline {
    std::vector<glm::vec3> points;
    glm::vec4 colour;  // alpha fades along the line from start to end by `fade`
    float fade = 0.f;
  };
  std::vector<Bone> bones;
  std::vector<Ball> balls;
  std::vector<Polyline> lines;
  glm::vec3 grid_centre{0.f};  // on the ground plane (y = ground height)
  float grid_half_extent_m = 6.f;
  float grid_step_m = 0.5f;
  glm::vec3 background_top{0.23f, 0.25f, 0.29f}, background_bottom{0.12f, 0.12f, 0.14f};
};

// The GL renderer; create it after the context is current, destroy it before.
std::unique_ptr<EditorRenderer> make_gl_editor_renderer();

}  // namespace labanseg
