// The labanseg-editor application: a GLFW window with an OpenGL 3.3 core context, Dear ImGui,
// the document, the panels, the background segmentation jobs, the menu bar, the file browser,
// recent files, dropped files, autosave and crash recovery, and headless screenshots.
// main.cpp drives it interactively or headless; the UI tests drive it frame by frame,
// feeding ImGui input through frame()'s hook.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "file_browser.h"
#include "labanseg/editor_panels.h"
#include "recent_files.h"

struct GLFWwindow;
struct ImGuiIO;

namespace labanseg {

struct EditorOptions {
  std::vector<std::string> inputs;  // takes or projects (.lsproj) to open; the last one wins
  std::string project_path;         // --project: the project file a take's first save writes
  std::string model_path;           // --model: the Effort model (default: assets/models/effort.lsm)
  std::string method;               // --method: the method to start with
  std::string roles_path;           // --roles: role-map JSON for takes opened (not projects,
                                    // which store their own); "" = detect every role
  std::string screenshot;           // --screenshot FILE.png: headless, write the window, exit
  std::string panel_prefix;         // --panel-screenshots PREFIX: also PREFIX-<panel>.png
  int frames = 0;                   // --frames N: frames to run before the screenshot (headless)
  double autosave_s = 3.0;          // --autosave-seconds: delay after a change before autosaving
  bool headless = false;            // fixed 1/30 s steps, no vsync (screenshots, tests, bench)
  bool visible = true;              // the window is shown (needed for reading it back under Xvfb)
  int width = 1600, height = 900;
};

class EditorApp {
 public:
  // Creates the window and GL context, ImGui, the renderer; loads the Effort model (absent:
  // the LMA methods are disabled with a message) and opens `options.inputs`. Throws
  // std::runtime_error when no window can be created; errors opening a file are shown in the
  // status line (and returned by last_error()).
  explicit EditorApp(EditorOptions options);
  ~EditorApp();
  EditorApp(const EditorApp&) = delete;
  EditorApp& operator=(const EditorApp&) = delete;

  // Runs until the window closes (interactive), or for the headless screenshot. Returns the
  // process exit code.
  int run();

  // One frame: events, jobs and playback, the UI, rendering, autosave. `hook` runs after the
  // platform backend has written this frame's input into ImGuiIO and before ImGui::NewFrame,
  // so a test can set io.MousePos, io.MouseDown, io.KeysDown, characters.
  using InputHook = std::function<void(ImGuiIO&)>;
  void frame(const InputHook& hook = {});

  // Opens a take or a project (by extension: .lsproj/.json are projects), recovering an
  // autosave left by a crash when there is one. Returns false (and sets last_error) on failure;
  // the current document then stays.
  bool open_path(const std::string& path);
  // Saves to the project path (a take opened with --project has one); false when there is none
  // (the UI then asks for one) or writing fails.
  bool save();
  bool save_as(const std::string& path);
  // Writes the accepted clips and the state machine as a .glb (gltf_writer.h).
  bool export_glb(const std::string& path);
  // Opens dropped files on the next frame (the GLFW drop callback calls this).
  void drop_files(const std::vector<std::string>& paths);
  // Writes the next frame's window (and panels, when `panel_prefix` is not empty) as PNG.
  void request_screenshot(const std::string& path, const std::string& panel_prefix = "");
  // Blocks until the segmentation worker is idle, then runs one frame to apply its result.
  bool wait_for_jobs(double timeout_s = 60.0);
  // Runs frames until the worker has no job and no idle-time warm-up either (false after
  // `timeout_s`): the state an animator finds a moment after the last change (benchmarks).
  // `frames` (optional) receives how many frames it drew meanwhile.
  bool settle(double timeout_s = 60.0, int* frames = nullptr);

  EditorDocument& doc() { return doc_; }
  EditorUiState& ui() { return ui_; }
  const std::string& last_error() const { return last_error_; }
  GLFWwindow* window() const { return window_; }
  bool should_close() const;
  int autosave_count() const { return autosaves_; }
  // Seconds per frame over the last frames (CPU + GPU of this process, without vsync waits).
  double mean_frame_s() const { return frame_s_mean_; }

 private:
  void open_document(EditorDocument doc, const std::string& opened_path);
  void load_effort_model();
  void draw_menu_bar();
  void draw_dialogs();
  void tick_autosave(double now);
  void capture(const std::string& path, const std::string& panel_prefix);
  void fail(const std::string& message);
  void wait_for_events();  // one frame's events: polled, or waited for while a job runs
  static void drop_callback(GLFWwindow* window, int count, const char** paths);

  EditorOptions options_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<EditorRenderer> renderer_;
  EditorDocument doc_;
  EditorUiState ui_;
  std::unique_ptr<SegmentationJobs> jobs_;
  RecentFiles recent_;
  FileBrowser browser_;
  std::vector<std::string> dropped_;
  std::string last_error_;
  std::string screenshot_path_, screenshot_prefix_;
  double last_time_ = 0.0;
  double frame_start_s_ = 0.0;  // glfwGetTime() when the last frame began (after its events)
  double job_seen_s_ = -1.0;    // when a frame first saw the running job; < 0: none running
  double dirty_since_ = -1.0;
  std::uint64_t autosave_seen_revision_ = 0;
  int autosaves_ = 0;
  double frame_s_mean_ = 0.0;
  bool confirm_close_ = false;
  bool show_shortcuts_ = false;
};

}  // namespace labanseg
