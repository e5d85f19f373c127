// engine_host: a tiny "engine" that embeds labanseg the two ways an engine team would.
//
// - Tools side: its own GLFW window, OpenGL 3.3 context, Dear ImGui context and frame loop, with
//   its own windows (Outliner, Console) and the labanseg editor panels embedded in the rest of
//   the screen (labanseg/editor_panel.h): the host owns the EditorDocument and passes it in.
// - Game side: its "player character" plays the take and pushes its joint world positions to
//   the plugin's C ABI each tick (labanseg/labanseg.h: model, skeleton, stream, push, poll), and
//   the Console logs each motion the stream decided (the `ended` events of the body stream: final
//   span and Effort; `started` is provisional and `cancelled` retracts it, so neither is acted
//   on), as gameplay code would react to them.
//
//   engine_host TAKE [--model FILE.lsm] [--screenshot FILE.png [--frames N] [--game-seconds S]]
//
// --screenshot runs headless (fixed 1/30 s ticks, under xvfb-run): the game clock starts S
// seconds in (the frames before are pushed at start-up, as if the game had been running), N
// frames are drawn (N >= 3), the panels' segmentation job is awaited, the proposal under the
// playhead is selected, and the window is written as PNG.
// Exit code 0, or 1 with a one-line error.
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "labanseg/authoring/document/editor_document.h"
#include "labanseg/editor_panel.h"
#include "labanseg/labanseg.h"

namespace {

struct Args {
  std::string take, model, screenshot;
  int frames = 8;
  double game_seconds = 0.0;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--model")
      a.model = value();
    else if (arg == "--screenshot")
      a.screenshot = value();
    else if (arg == "--frames")
      a.frames = std::max(3, std::atoi(value().c_str()));
    else if (arg == "--game-seconds")
      a.game_seconds = std::max(0.0, std::atof(value().c_str()));
    else if (!arg.empty() && arg[0] == '-')
      throw std::runtime_error("unknown option " + arg);
    else
      a.take = arg;
  }
  if (a.take.empty()) {
    throw std::runtime_error(
        "usage: engine_host TAKE [--model FILE.lsm] [--screenshot FILE.png [--frames N] "
        "[--game-seconds S]]");
  }
  return a;
}

// Throws with the plugin's one-line message when a C call fails.
void check(labanseg_status status) {
  if (status != LABANSEG_OK) throw std::runtime_error(labanseg_last_error_message());
}

// The game side: one character streaming its pose to the plugin (C ABI only).
class PlayerCharacter {
 public:
  PlayerCharacter(const labanseg::LoadedTake& take, const std::string& model_path) : take_(take) {
    if (labanseg_abi_version() != LABANSEG_ABI_VERSION)
      throw std::runtime_error("labanseg ABI mismatch");
    check(labanseg_model_load_file(model_path.c_str(), &model_));
    std::vector<const char*> names;
    std::vector<int32_t> parents;
    for (const labanseg::Joint& j : take.take.skeleton.joints) {
      names.push_back(j.name.c_str());
      parents.push_back(j.parent);
    }
    labanseg_skeleton_desc desc{};
    desc.struct_size = sizeof desc;
    desc.joint_count = static_cast<int32_t>(names.size());
    desc.joint_names = names.data();
    desc.parents = parents.data();
    desc.native_fps = take.native_fps();
    check(labanseg_skeleton_create(&desc, &skeleton_));
    check(labanseg_stream_create(model_, skeleton_, nullptr, &stream_));
    xyz_.resize(names.size() * 3);
  }
  ~PlayerCharacter() {
    labanseg_stream_free(stream_);
    labanseg_skeleton_free(skeleton_);
    labanseg_model_free(model_);
  }
  PlayerCharacter(const PlayerCharacter&) = delete;
  PlayerCharacter& operator=(const PlayerCharacter&) = delete;

  // Pushes every native frame up to game time `t` seconds (the take loops), then polls.
  void tick(double t) {
    const int n = take_.native_frame_count();
    const double fps = take_.native_fps();
    while (static_cast<double>(next_frame_) / fps <= t) {
      const int f = static_cast<int>(next_frame_ % n);
      if (f == 0 && next_frame_ > 0)
        labanseg_stream_finish(stream_);  // the take loops: a new stream
      for (int j = 0; j < take_.world.joint_count; ++j) {
        for (int a = 0; a < 3; ++a) {
          xyz_[static_cast<std::size_t>(3 * j + a)] =
              static_cast<float>(take_.world.position_at(f, j)[a]);
        }
      }
      labanseg_stream_push(stream_, xyz_.data(), xyz_.size(),
                           static_cast<double>(next_frame_) / fps);
      ++next_frame_;
    }
    labanseg_event events[16];
    size_t count = 0;
    while (labanseg_stream_poll(stream_, events, 16, sizeof(labanseg_event), &count) ==
               LABANSEG_OK &&
           count > 0) {
      for (size_t k = 0; k < count; ++k) log_event(events[k]);
    }
  }

  const std::deque<std::string>& log() const { return log_; }
  long long frames_pushed() const { return next_frame_; }
  int events() const { return events_; }    // every event polled
  int motions() const { return motions_; }  // the body stream's ended events

 private:
  // Gameplay reacts to final decisions only: the body stream's ended events.
  void log_event(const labanseg_event& e) {
    ++events_;
    if (e.stream != LABANSEG_STREAM_BODY || e.kind != LABANSEG_EVENT_ENDED) return;
    ++motions_;
    std::string words;
    for (int f = 0; f < LABANSEG_EFFORT_FACTOR_COUNT; ++f) {
      if (e.element[f] == 1) continue;
      if (!words.empty()) words += " ";
      words += labanseg_effort_element_name(f, e.element[f]);
    }
    char line[256];
    const char* side = e.limb == LABANSEG_LIMB_LEFT_ARM    ? "L arm"
                       : e.limb == LABANSEG_LIMB_RIGHT_ARM ? "R arm"
                                                           : "leg";
    std::snprintf(line, sizeof line, "#%u %s %.2f-%.2f s %.2f %s", e.motion, side, e.start_s,
                  e.end_s, e.confidence, words.empty() ? "neutral" : words.c_str());
    log_.push_back(line);
    while (log_.size() > 200) log_.pop_front();
  }

  const labanseg::LoadedTake& take_;
  labanseg_model model_{};
  labanseg_skeleton skeleton_{};
  labanseg_stream stream_{};
  std::vector<float> xyz_;
  long long next_frame_ = 0;
  int events_ = 0;
  int motions_ = 0;
  std::deque<std::string> log_;
};

// The engine's own tool windows in the left column.
void draw_engine_windows(const PlayerCharacter& player, double game_t, bool& follow_clock,
                         float width, float top, float height) {
  ImGui::SetNextWindowPos(ImVec2(0.f, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, height * 0.42f), ImGuiCond_Always);
  ImGui::Begin("Outliner", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  ImGui::TextDisabled("World");
  ImGui::BulletText("Directional light");
  ImGui::BulletText("Main camera");
  ImGui::BulletText("Player (mocap, labanseg stream)");
  ImGui::Indent();
  ImGui::Text("game clock  %.2f s", game_t);
  ImGui::Text("frames pushed  %lld", player.frames_pushed());
  ImGui::Text("segment events  %d", player.events());
  ImGui::Text("motions ended  %d", player.motions());
  ImGui::Unindent();
  ImGui::Separator();
  ImGui::Checkbox("Editor follows the game clock", &follow_clock);
  ImGui::TextDisabled("liblabanseg ABI %u, %s", labanseg_abi_version(), labanseg_version_string());
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(0.f, top + height * 0.42f), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, height * 0.58f), ImGuiCond_Always);
  ImGui::Begin("Console", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  ImGui::TextDisabled("gameplay: labanseg motions ended (start-end, confidence, Effort)");
  ImGui::Separator();
  ImGui::BeginChild("log");
  for (const std::string& line : player.log()) ImGui::TextUnformatted(line.c_str());
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.f);
  ImGui::EndChild();
  ImGui::End();
}

// What a tool might do from the host side: select the merged proposal under the playhead, so
// the Effort panel shows it.
void select_proposal_at(labanseg::EditorDocument& doc, labanseg::EditorUiState& ui) {
  const labanseg::ProposalSet* set = doc.proposals(doc.current_method());
  const labanseg::ProposalRow* row = set != nullptr ? set->row(labanseg::kRowMerged) : nullptr;
  if (row == nullptr || doc.take() == nullptr) return;
  const int f30 = doc.take()->frame30_at(ui.playhead_s);
  for (std::size_t i = 0; i < row->segments.size(); ++i) {
    if (row->segments[i].start_frame30 <= f30 && f30 <= row->segments[i].end_frame30) {
      ui.selection.kind = labanseg::SelectionKind::kProposal;
      ui.selection.method = set->method;
      ui.selection.limb = labanseg::kRowMerged;
      ui.selection.index = static_cast<int>(i);
      return;
    }
  }
}

bool write_screenshot(GLFWwindow* window, const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window, &w, &h);
  std::vector<unsigned char> pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  std::vector<unsigned char> flipped(pixels.size());
  for (int y = 0; y < h; ++y) {
    std::copy_n(&pixels[static_cast<std::size_t>(h - 1 - y) * row], row,
                &flipped[static_cast<std::size_t>(y) * row]);
  }
  for (std::size_t i = 3; i < flipped.size(); i += 4) flipped[i] = 255;
  return stbi_write_png(path.c_str(), w, h, 4, flipped.data(), static_cast<int>(row)) != 0;
}

int run(const Args& args) {
  const bool headless = !args.screenshot.empty();
  const std::string model = args.model.empty() ? "assets/models/effort.lsm" : args.model;

  // [engine] window, GL context, ImGui — the host owns all of it.
  // A loaded X server (Xvfb in CI) can refuse a connection for a moment: three tries.
  bool glfw_ready = false;
  for (int attempt = 0; attempt < 3 && !glfw_ready; ++attempt) {
    glfw_ready = glfwInit() == GLFW_TRUE;
    if (!glfw_ready) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (!glfw_ready)
    throw std::runtime_error("cannot initialise GLFW (no display? run under xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* window =
      glfwCreateWindow(1600, 900, "engine_host (labanseg embedded)", nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    throw std::runtime_error("cannot create an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(headless ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGuiContext* imgui = ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int exit_code = 0;
  {
    // [engine] the document the tools edit, and the game's character.
    labanseg::EditorDocument doc;
    doc.reset(labanseg::load_take_for_editor(args.take));
    PlayerCharacter player(*doc.take(), model);
    // [labanseg] the embedded panels, drawing into the host's ImGui and GL context.
    labanseg::EditorPanel panel;
    if (panel.load_effort_model(model)) {
      doc.set_current_method("lma");  // the default method, with its heatmap
    } else {
      std::fprintf(stderr, "engine_host: %s\n", panel.effort_model_message().c_str());
    }

    double game_t = args.game_seconds;
    bool follow_clock = true;
    double last = glfwGetTime();
    for (int frame = 0; !glfwWindowShouldClose(window); ++frame) {
      glfwPollEvents();
      const double now = glfwGetTime();
      const double dt = headless ? 1.0 / 30.0 : std::min(0.1, now - last);
      last = now;
      game_t += dt;
      player.tick(game_t);  // the game's update
      if (follow_clock)
        panel.ui().playhead_s = std::fmod(game_t, std::max(1e-3, doc.take()->duration_s()));

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      float menu_h = 0.f;
      if (ImGui::BeginMainMenuBar()) {
        menu_h = ImGui::GetWindowSize().y;
        if (ImGui::BeginMenu("Engine")) {
          if (ImGui::MenuItem("Quit")) glfwSetWindowShouldClose(window, GLFW_TRUE);
          ImGui::EndMenu();
        }
        ImGui::TextDisabled("| scene: mocap_stage   |   tools: labanseg (embedded panel)");
        ImGui::EndMainMenuBar();
      }
      const ImVec2 display = ImGui::GetIO().DisplaySize;
      const float left = 380.f;
      draw_engine_windows(player, game_t, follow_clock, left, menu_h, display.y - menu_h);
      // dt 0 when following: the game clock drives the playhead, not the panel's playback.
      panel.draw(doc, follow_clock ? 0.0 : dt,
                 labanseg::PanelRegion{left, menu_h, display.x - left, display.y - menu_h}, imgui);
      ImGui::Render();

      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      glViewport(0, 0, w, h);
      glClearColor(0.06f, 0.06f, 0.07f, 1.f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      // Headless: wait for the panels' first segmentation, let one frame apply it, select the
      // proposal under the playhead, and write the frame after.
      if (headless && frame + 2 == args.frames) panel.wait_idle(120.0);
      if (headless && frame + 1 == args.frames) select_proposal_at(doc, panel.ui());
      if (headless && frame == args.frames) {
        glFinish();
        if (!write_screenshot(window, args.screenshot)) {
          std::fprintf(stderr, "engine_host: cannot write %s\n", args.screenshot.c_str());
          exit_code = 1;
        } else {
          std::printf("engine_host: wrote %s (%lld frames pushed, %d events, %d motions ended)\n",
                      args.screenshot.c_str(), player.frames_pushed(), player.events(),
                      player.motions());
        }
        glfwSetWindowShouldClose(window, GLFW_TRUE);
      }
      glfwSwapBuffers(window);
    }
  }  // the panel's GL renderer goes while the context is current

  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(imgui);
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "engine_host: %s\n", e.what());
    return 1;
  }
}
