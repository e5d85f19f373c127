// The OpenGL 3.3 core EditorRenderer (skeleton_renderer.h).
#define GL_GLEXT_PROTOTYPES 1
#include "skeleton_renderer.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace labanseg {
namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec3 v_normal;
out vec3 v_world;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_normal = mat3(transpose(inverse(u_model))) * a_normal;
  gl_Position = u_view_proj * w;
})";

const char* kMeshFs = R"(#version 330 core
in vec3 v_normal;
in vec3 v_world;
uniform vec3 u_colour;
uniform vec3 u_eye;
out vec4 o_colour;
void main() {
  vec3 n = normalize(v_normal);
  vec3 key = normalize(vec3(0.4, 0.9, 0.35));
  vec3 view = normalize(u_eye - v_world);
  float diffuse = max(dot(n, key), 0.0);
  float rim = pow(1.0 - max(dot(n, view), 0.0), 2.0);
  float head = max(dot(n, view), 0.0);
  vec3 c = u_colour * (0.28 + 0.55 * diffuse + 0.25 * head) + vec3(0.18) * rim;
  o_colour = vec4(c, 1.0);
})";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_colour;
uniform mat4 u_view_proj;
out vec4 v_colour;
out vec3 v_world;
void main() {
  v_colour = a_colour;
  v_world = a_pos;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
})";

const char* kLineFs = R"(#version 330 core
in vec4 v_colour;
in vec3 v_world;
uniform vec3 u_fade_centre;
uniform float u_fade_radius;
out vec4 o_colour;
void main() {
  float d = length(v_world.xz - u_fade_centre.xz);
  float fade = u_fade_radius > 0.0 ? clamp(1.0 - d / u_fade_radius, 0.0, 1.0) : 1.0;
  o_colour = vec4(v_colour.rgb, v_colour.a * fade);
})";

const char* kBackgroundVs = R"(#version 330 core
out float v_t;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  v_t = p.y;
  gl_Position = vec4(p * 2.0 - 1.0, 0.999, 1.0);
})";

const char* kBackgroundFs = R"(#version 330 core
in float v_t;
uniform vec3 u_top;
uniform vec3 u_bottom;
out vec4 o_colour;
void main() { o_colour = vec4(mix(u_bottom, u_top, clamp(v_t, 0.0, 1.0)), 1.0); })";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    std::fprintf(stderr, "labanseg-editor: shader: %s\n", log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  return p;
}

struct Mesh {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
};

// Triangles (position, normal) into a VAO.
Mesh upload_mesh(const std::vector<glm::vec3>& pos_normal) {
  Mesh m;
  glGenVertexArrays(1, &m.vao);
  glGenBuffers(1, &m.vbo);
  glBindVertexArray(m.vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pos_normal.size() * sizeof(glm::vec3)),
               pos_normal.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 2 * sizeof(glm::vec3), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 2 * sizeof(glm::vec3),
                        reinterpret_cast<void*>(sizeof(glm::vec3)));
  m.count = static_cast<GLsizei>(pos_normal.size() / 2);
  glBindVertexArray(0);
  return m;
}

void add_triangle(std::vector<glm::vec3>& out, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
  for (const glm::vec3& p : {a, b, c}) {
    out.push_back(p);
    out.push_back(n);
  }
}

// A bone octahedron from y = 0 to y = 1, widest (half-width 1) at y = 0.12, flat-shaded.
std::vector<glm::vec3> bone_mesh() {
  std::vector<glm::vec3> v;
  const glm::vec3 base(0, 0, 0), tip(0, 1, 0);
  const glm::vec3 ring[4] = {{1, 0.12f, 0}, {0, 0.12f, -1}, {-1, 0.12f, 0}, {0, 0.12f, 1}};
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 a = ring[i], b = ring[(i + 1) % 4];
    add_triangle(v, base, b, a);
    add_triangle(v, a, b, tip);
  }
  return v;
}

// A unit sphere (smooth normals) from latitude/longitude bands.
std::vector<glm::vec3> sphere_mesh(int bands = 7, int segments = 12) {
  std::vector<glm::vec3> v;
  auto point = [&](int i, int j) {
    const float th = static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(bands);
    const float ph = 2.f * static_cast<float>(M_PI) * static_cast<float>(j) / static_cast<float>(segments);
    return glm::vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
  };
  for (int i = 0; i < bands; ++i) {
    for (int j = 0; j < segments; ++j) {
      const glm::vec3 a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      for (const glm::vec3& p : {a, c, b, a, d, c}) {
        v.push_back(p);
        v.push_back(p);
      }
    }
  }
  return v;
}

class GlEditorRenderer final : public EditorRenderer {
 public:
  GlEditorRenderer() {
    mesh_prog_ = program(kMeshVs, kMeshFs);
    line_prog_ = program(kLineVs, kLineFs);
    bg_prog_ = program(kBackgroundVs, kBackgroundFs);
    bone_ = upload_mesh(bone_mesh());
    sphere_ = upload_mesh(sphere_mesh());
    glGenVertexArrays(1, &line_vao_);
    glGenBuffers(1, &line_vbo_);
    glBindVertexArray(line_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 7 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 7 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glGenVertexArrays(1, &empty_vao_);
    glBindVertexArray(0);
  }

  ~GlEditorRenderer() override {
    release_targets();
    for (auto& [slot, tex] : images_) glDeleteTextures(1, &tex.id);
    for (Mesh* m : {&bone_, &sphere_}) {
      glDeleteBuffers(1, &m->vbo);
      glDeleteVertexArrays(1, &m->vao);
    }
    glDeleteBuffers(1, &line_vbo_);
    glDeleteVertexArrays(1, &line_vao_);
    glDeleteVertexArrays(1, &empty_vao_);
    glDeleteProgram(mesh_prog_);
    glDeleteProgram(line_prog_);
    glDeleteProgram(bg_prog_);
  }

  void* render_viewport(const ViewportScene& scene, int width, int height) override {
    if (width < 1 || height < 1) return nullptr;
    ensure_targets(width, height);
    GLint prev_fbo = 0, prev_viewport[4];
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
    glGetIntegerv(GL_VIEWPORT, prev_viewport);

    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glClearColor(0.f, 0.f, 0.f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Background gradient (depth write off).
    glDepthMask(GL_FALSE);
    glUseProgram(bg_prog_);
    glUniform3fv(glGetUniformLocation(bg_prog_, "u_top"), 1, glm::value_ptr(scene.background_top));
    glUniform3fv(glGetUniformLocation(bg_prog_, "u_bottom"), 1, glm::value_ptr(scene.background_bottom));
    glBindVertexArray(empty_vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);

    const glm::mat4 view_proj = scene.projection * scene.view;

    // Grid and trails (blended lines).
    std::vector<float> lines;
    auto vertex = [&](glm::vec3 p, glm::vec4 c) {
      lines.insert(lines.end(), {p.x, p.y, p.z, c.r, c.g, c.b, c.a});
    };
    const float e = scene.grid_half_extent_m, step = scene.grid_step_m;
    const int n = static_cast<int>(std::round(e / step));
    const glm::vec3 gc = scene.grid_centre;
    const glm::vec3 snapped(std::round(gc.x / step) * step, gc.y, std::round(gc.z / step) * step);
    for (int i = -n; i <= n; ++i) {
      const float o = static_cast<float>(i) * step;
      const bool major = (i + static_cast<int>(std::round(snapped.x / step))) % 4 == 0;
      const glm::vec4 c = major ? glm::vec4(0.55f, 0.57f, 0.62f, 0.55f) : glm::vec4(0.45f, 0.47f, 0.52f, 0.28f);
      vertex(snapped + glm::vec3(o, 0, -e), c);
      vertex(snapped + glm::vec3(o, 0, e), c);
      const bool major_z = (i + static_cast<int>(std::round(snapped.z / step))) % 4 == 0;
      const glm::vec4 cz = major_z ? glm::vec4(0.55f, 0.57f, 0.62f, 0.55f) : glm::vec4(0.45f, 0.47f, 0.52f, 0.28f);
      vertex(snapped + glm::vec3(-e, 0, o), cz);
      vertex(snapped + glm::vec3(e, 0, o), cz);
    }
    const std::size_t grid_vertices = lines.size() / 7;
    std::vector<std::pair<std::size_t, std::size_t>> strips;
    for (const ViewportScene::Polyline& pl : scene.lines) {
      const std::size_t first = lines.size() / 7;
      for (std::size_t k = 0; k < pl.points.size(); ++k) {
        const float t = pl.points.size() > 1 ? static_cast<float>(k) / static_cast<float>(pl.points.size() - 1) : 1.f;
        glm::vec4 c = pl.colour;
        c.a *= 1.f - pl.fade * (1.f - t);
        vertex(pl.points[k], c);
      }
      strips.emplace_back(first, pl.points.size());
    }
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(line_prog_);
    glUniformMatrix4fv(glGetUniformLocation(line_prog_, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    glBindVertexArray(line_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(float)), lines.data(),
                 GL_STREAM_DRAW);
    glUniform3fv(glGetUniformLocation(line_prog_, "u_fade_centre"), 1, glm::value_ptr(snapped));
    glUniform1f(glGetUniformLocation(line_prog_, "u_fade_radius"), e);
    glDepthMask(GL_FALSE);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(grid_vertices));
    glDepthMask(GL_TRUE);

    // Skeleton.
    glDisable(GL_BLEND);
    glUseProgram(mesh_prog_);
    glUniformMatrix4fv(glGetUniformLocation(mesh_prog_, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(glGetUniformLocation(mesh_prog_, "u_eye"), 1, glm::value_ptr(scene.eye));
    const GLint u_model = glGetUniformLocation(mesh_prog_, "u_model");
    const GLint u_colour = glGetUniformLocation(mesh_prog_, "u_colour");
    glBindVertexArray(bone_.vao);
    for (const ViewportScene::Bone& b : scene.bones) {
      const glm::vec3 d = b.b - b.a;
      const float len = glm::length(d);
      if (len < 1e-5f) continue;
      const glm::vec3 y = d / len;
      const glm::vec3 helper = std::abs(y.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
      const glm::vec3 x = glm::normalize(glm::cross(helper, y));
      const glm::vec3 z = glm::cross(x, y);
      const float r = std::min(b.radius_m, 0.2f * len);
      glm::mat4 m(1.f);
      m[0] = glm::vec4(x * r, 0.f);
      m[1] = glm::vec4(d, 0.f);
      m[2] = glm::vec4(z * r, 0.f);
      m[3] = glm::vec4(b.a, 1.f);
      glUniformMatrix4fv(u_model, 1, GL_FALSE, glm::value_ptr(m));
      glUniform3fv(u_colour, 1, glm::value_ptr(b.colour));
      glDrawArrays(GL_TRIANGLES, 0, bone_.count);
    }
    glBindVertexArray(sphere_.vao);
    for (const ViewportScene::Ball& s : scene.balls) {
      glm::mat4 m = glm::translate(glm::mat4(1.f), s.centre);
      m = glm::scale(m, glm::vec3(s.radius_m));
      glUniformMatrix4fv(u_model, 1, GL_FALSE, glm::value_ptr(m));
      glUniform3fv(u_colour, 1, glm::value_ptr(s.colour));
      glDrawArrays(GL_TRIANGLES, 0, sphere_.count);
    }

    // Trails over the skeleton's depth but drawn after it, blended.
    glEnable(GL_BLEND);
    glUseProgram(line_prog_);
    glBindVertexArray(line_vao_);
    glUniform1f(glGetUniformLocation(line_prog_, "u_fade_radius"), 0.f);
    glLineWidth(line_width_ok_ ? 2.5f : 1.f);
    if (glGetError() != GL_NO_ERROR) line_width_ok_ = false;
    for (const auto& [first, count] : strips) {
      glDrawArrays(GL_LINE_STRIP, static_cast<GLint>(first), static_cast<GLsizei>(count));
    }
    glLineWidth(1.f);

    // Resolve.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);

    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_DEPTH_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(prev_fbo));
    glViewport(prev_viewport[0], prev_viewport[1], prev_viewport[2], prev_viewport[3]);
    return reinterpret_cast<void*>(static_cast<std::uintptr_t>(resolve_tex_));
  }

  void* upload_image(int slot, int width, int height, const std::uint8_t* rgba) override {
    Image& img = images_[slot];
    if (img.id == 0) {
      glGenTextures(1, &img.id);
      glBindTexture(GL_TEXTURE_2D, img.id);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glBindTexture(GL_TEXTURE_2D, img.id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    glBindTexture(GL_TEXTURE_2D, 0);
    return reinterpret_cast<void*>(static_cast<std::uintptr_t>(img.id));
  }

 private:
  void ensure_targets(int width, int height) {
    if (width == width_ && height == height_) return;
    release_targets();
    width_ = width;
    height_ = height;
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    // 2x by default (4x costs ~10 % more frame time on llvmpipe); LABANSEG_VIEWPORT_SAMPLES=1|2|4.
    int wanted = 2;
    if (const char* env = std::getenv("LABANSEG_VIEWPORT_SAMPLES")) wanted = std::atoi(env);
    const GLsizei samples = std::min(std::max(1, wanted), std::max(1, max_samples));
    glGenRenderbuffers(1, &msaa_colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glGenRenderbuffers(1, &msaa_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glGenFramebuffers(1, &msaa_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);

    glGenTextures(1, &resolve_tex_);
    glBindTexture(GL_TEXTURE_2D, resolve_tex_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glGenFramebuffers(1, &resolve_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, resolve_tex_, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  void release_targets() {
    if (msaa_fbo_) glDeleteFramebuffers(1, &msaa_fbo_);
    if (resolve_fbo_) glDeleteFramebuffers(1, &resolve_fbo_);
    if (msaa_colour_) glDeleteRenderbuffers(1, &msaa_colour_);
    if (msaa_depth_) glDeleteRenderbuffers(1, &msaa_depth_);
    if (resolve_tex_) glDeleteTextures(1, &resolve_tex_);
    msaa_fbo_ = resolve_fbo_ = msaa_colour_ = msaa_depth_ = resolve_tex_ = 0;
    width_ = height_ = 0;
  }

  struct Image {
    GLuint id = 0;
  };

  GLuint mesh_prog_ = 0, line_prog_ = 0, bg_prog_ = 0;
  Mesh bone_, sphere_;
  GLuint line_vao_ = 0, line_vbo_ = 0, empty_vao_ = 0;
  GLuint msaa_fbo_ = 0, resolve_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0, resolve_tex_ = 0;
  int width_ = 0, height_ = 0;
  bool line_width_ok_ = true;
  std::map<int, Image> images_;
};

}  // namespace

std::unique_ptr<EditorRenderer> make_gl_editor_renderer() {
  return std::make_unique<GlEditorRenderer>();
}

}  // namespace labanseg
