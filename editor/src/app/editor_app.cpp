// EditorApp (editor_app.h).
#define GL_GLEXT_PROTOTYPES 1
#include "editor_app.h"

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <utility>

#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/export/gltf_writer.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"
#include "skeleton_renderer.h"

namespace labanseg {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kProjectExtensions = {".lsproj", ".json"};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_autosave_path(const std::string& path) { return ends_with(path, ".autosave"); }

bool is_project_path(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".lsproj" || ext == ".json" || is_autosave_path(path);
}

std::string default_model_path() {
  if (const char* env = std::getenv("LABANSEG_EFFORT_MODEL"); env != nullptr && *env != '\0') return env;
  const std::string relative = "assets/models/effort.lsm";
  std::error_code ec;
  if (fs::exists(relative, ec)) return relative;
#ifdef LABANSEG_DEFAULT_EFFORT_MODEL
  return LABANSEG_DEFAULT_EFFORT_MODEL;
#else
  return relative;
#endif
}

void apply_style() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.f;
  s.FrameRounding = 3.f;
  s.GrabRounding = 3.f;
  s.PopupRounding = 4.f;
  s.ScrollbarRounding = 4.f;
  s.WindowBorderSize = 1.f;
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(7, 5);
  s.WindowPadding = ImVec2(9, 7);
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.105f, 0.11f, 0.125f, 1.f);
  c[ImGuiCol_ChildBg] = ImVec4(0.f, 0.f, 0.f, 0.f);
  c[ImGuiCol_TitleBg] = ImVec4(0.13f, 0.14f, 0.16f, 1.f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.16f, 0.19f, 0.24f, 1.f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.14f, 0.15f, 0.17f, 1.f);
  c[ImGuiCol_FrameBg] = ImVec4(0.18f, 0.19f, 0.22f, 1.f);
  c[ImGuiCol_FrameBgHovered] = ImVec4(0.24f, 0.26f, 0.30f, 1.f);
  c[ImGuiCol_FrameBgActive] = ImVec4(0.28f, 0.31f, 0.37f, 1.f);
  c[ImGuiCol_Button] = ImVec4(0.22f, 0.25f, 0.30f, 1.f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.28f, 0.34f, 0.42f, 1.f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.31f, 0.40f, 0.52f, 1.f);
  c[ImGuiCol_Header] = ImVec4(0.22f, 0.27f, 0.34f, 1.f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.27f, 0.33f, 0.42f, 1.f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.45f, 0.62f, 0.86f, 1.f);
  c[ImGuiCol_CheckMark] = ImVec4(0.55f, 0.75f, 1.f, 1.f);
  c[ImGuiCol_PlotHistogram] = ImVec4(0.36f, 0.62f, 0.92f, 1.f);
  c[ImGuiCol_Border] = ImVec4(0.22f, 0.23f, 0.27f, 1.f);
}

void load_font() {
  ImGuiIO& io = ImGui::GetIO();
  const char* candidates[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                              "/usr/share/fonts/TTF/DejaVuSans.ttf"};
  for (const char* f : candidates) {
    std::error_code ec;
    if (fs::exists(f, ec)) {
      io.Fonts->AddFontFromFileTTF(f, 15.f);
      return;
    }
  }
  io.Fonts->AddFontDefault();
}

double now_s() { return glfwGetTime(); }

// GLFW's last error description, for the message when initialisation fails.
std::string g_glfw_error;
void remember_glfw_error(int /*code*/, const char* description) {
  g_glfw_error = description != nullptr ? description : "";
}

// glfwInit, tried three times 0.2 s apart: a loaded X server (Xvfb under CI) can refuse a
// connection for a moment. Throws with GLFW's own reason when every try fails.
void init_glfw() {
  glfwSetErrorCallback(remember_glfw_error);
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (glfwInit()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  throw std::runtime_error("labanseg-editor: cannot initialise GLFW (no display?)" +
                           (g_glfw_error.empty() ? std::string() : ": " + g_glfw_error));
}

}  // namespace

// [SECTION] Lifetime

EditorApp::EditorApp(EditorOptions options) : options_(std::move(options)) {
  init_glfw();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_VISIBLE, options_.visible ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(options_.width, options_.height, "labanseg editor", nullptr, nullptr);
  if (window_ == nullptr) {
    glfwTerminate();
    throw std::runtime_error("labanseg-editor: cannot create an OpenGL 3.3 core window");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(options_.headless ? 0 : 1);
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, &EditorApp::drop_callback);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is computed; nothing to remember
  apply_style();
  load_font();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  renderer_ = make_gl_editor_renderer();
  ui_.renderer = renderer_.get();
  jobs_ = std::make_unique<SegmentationJobs>();
  jobs_->set_on_job_end([] { glfwPostEmptyEvent(); });  // the paced loop draws the result at once
  recent_.load();
  load_effort_model();
  last_time_ = now_s();
  for (const std::string& input : options_.inputs) open_path(input);
  if (!options_.method.empty()) doc_.set_current_method(options_.method);
}

EditorApp::~EditorApp() {
  jobs_.reset();
  renderer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void EditorApp::load_effort_model() {
  const std::string path = options_.model_path.empty() ? default_model_path() : options_.model_path;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    ui_.effort_model_message = "no Effort model at " + path +
                               " (train one with `labanseg train --out assets/models/effort.lsm`, or pass --model)";
    return;
  }
  try {
    auto model = std::make_shared<EffortModel>(read_effort_model_file(path));
    std::string message;
    if (model->check_feature_bank(&message) != Status::kOk) {
      ui_.effort_model_message = path + ": " + message;
      return;
    }
    ui_.effort_model = model;
    ui_.effort_model_message = path;
  } catch (const std::exception& e) {
    ui_.effort_model_message = e.what();
  }
}

void EditorApp::fail(const std::string& message) {
  last_error_ = message;
  ui_.status = message;
  std::fprintf(stderr, "labanseg-editor: %s\n", message.c_str());
}

bool EditorApp::should_close() const { return glfwWindowShouldClose(window_) != 0 && !confirm_close_; }

void EditorApp::drop_callback(GLFWwindow* window, int count, const char** paths) {
  auto* app = static_cast<EditorApp*>(glfwGetWindowUserPointer(window));
  std::vector<std::string> files;
  for (int i = 0; i < count; ++i) files.emplace_back(paths[i]);
  app->drop_files(files);
}

void EditorApp::drop_files(const std::vector<std::string>& paths) {
  dropped_.insert(dropped_.end(), paths.begin(), paths.end());
}

// [SECTION] Files

void EditorApp::open_document(EditorDocument doc, const std::string& opened_path) {
  if (doc_.is_dirty() && doc_.has_take()) {
    try {
      doc_.set_view_json(ui_view_to_json(ui_));
      doc_.autosave();  // the previous work stays recoverable
    } catch (const std::exception&) {
    }
  }
  doc_ = std::move(doc);
  EditorUiState fresh;
  fresh.renderer = ui_.renderer;
  fresh.effort_model = ui_.effort_model;
  fresh.effort_model_message = ui_.effort_model_message;
  fresh.auto_layout = ui_.auto_layout;
  ui_ = std::move(fresh);
  if (!doc_.view_json().empty()) ui_view_from_json(doc_.view_json(), ui_);
  dirty_since_ = -1.0;
  autosave_seen_revision_ = doc_.revision();
  recent_.add(opened_path);
  last_error_.clear();
  const std::string name = fs::path(opened_path).filename().string();
  ui_.status = doc_.recovered() ? "Recovered unsaved work for " + name + " (save to keep it)" : "Opened " + name;
  glfwSetWindowTitle(window_, ("labanseg editor - " + name).c_str());
}

bool EditorApp::open_path(const std::string& path) {
  try {
    if (is_autosave_path(path)) {
      open_document(EditorDocument::recover(path), path);
      return true;
    }
    if (is_project_path(path)) {
      const std::string recovery = EditorDocument::find_recovery(path, "");
      open_document(recovery.empty() ? EditorDocument::open_project(path) : EditorDocument::recover(recovery), path);
      return true;
    }
    // A take; with --project naming an existing project, that project is opened instead.
    std::error_code ec;
    if (!options_.project_path.empty() && fs::exists(options_.project_path, ec)) {
      return open_path(options_.project_path);
    }
    const std::string abs = fs::absolute(path, ec).lexically_normal().string();
    std::string recovery = EditorDocument::find_recovery(options_.project_path, "");
    if (recovery.empty()) recovery = EditorDocument::find_recovery("", abs);
    if (!recovery.empty()) {
      open_document(EditorDocument::recover(recovery), path);
      return true;
    }
    EditorDocument doc;
    // A new take starts with the product's method when it can run (projects restore their own).
    LoadOptions load;
    load.roles_path = options_.roles_path;  // stored in the project on save
    doc.reset(load_take_for_editor(abs, load), ui_.effort_model ? "lma" : "velocity");
    if (!options_.project_path.empty()) doc.set_project_path(options_.project_path);
    open_document(std::move(doc), path);
    return true;
  } catch (const std::exception& e) {
    fail(e.what());
    return false;
  }
}

bool EditorApp::save() {
  if (doc_.project_path().empty()) {
    const std::string take = doc_.has_take() ? fs::path(doc_.take()->path).stem().string() : "untitled";
    browser_.open(FileBrowser::Mode::kSave, "Save project", "save", kProjectExtensions, "", take + ".lsproj");
    return false;
  }
  return save_as(doc_.project_path());
}

bool EditorApp::save_as(const std::string& path) {
  if (!doc_.has_take()) return false;
  try {
    doc_.set_view_json(ui_view_to_json(ui_));
    doc_.save_project(path);
    recent_.add(path);
    dirty_since_ = -1.0;
    ui_.status = "Saved " + fs::path(path).filename().string();
    glfwSetWindowTitle(window_, ("labanseg editor - " + fs::path(path).filename().string()).c_str());
    return true;
  } catch (const std::exception& e) {
    fail(e.what());
    return false;
  }
}

bool EditorApp::export_glb(const std::string& path) {
  const LoadedTake* take = doc_.take();
  if (take == nullptr) return false;
  try {
    const std::vector<ExportClip> clips = doc_.export_clips();
    write_glb(path, take->take, clips, doc_.state_machine());
    ui_.status = "Exported " + std::to_string(clips.size()) + " clips to " + fs::path(path).filename().string();
    last_error_.clear();
    return true;
  } catch (const std::exception& e) {
    fail(std::string("export: ") + e.what());
    return false;
  }
}

// [SECTION] Frame

void EditorApp::wait_for_events() {
  // While proposals compute on a machine with few cores, a frame with no input waits for one,
  // for the job's end (it posts an empty event), or until the job is kFirstWaitS old and then
  // 1 / kJobFramesPerSecond s after the last frame: with a software rasteriser (llvmpipe) the
  // drawing takes every core it is given, and the job would wait behind it. A short job (a
  // slider step) so gets the cores to itself; a long one (opening a take) shares them. Input
  // is answered at once.
  constexpr double kFirstWaitS = 0.25;
  constexpr double kJobFramesPerSecond = 15.0;
  constexpr unsigned kPacedBelowCores = 4;
  const double now = now_s();
  if (jobs_->busy() && std::thread::hardware_concurrency() < kPacedBelowCores) {
    if (job_seen_s_ < 0.0) job_seen_s_ = now;
    const double until = std::max(frame_start_s_ + 1.0 / kJobFramesPerSecond, job_seen_s_ + kFirstWaitS);
    if (now < until) {
      glfwWaitEventsTimeout(until - now);
    } else {
      glfwPollEvents();
    }
  } else {
    job_seen_s_ = -1.0;
    glfwPollEvents();
  }
  frame_start_s_ = now_s();
}

void EditorApp::frame(const InputHook& hook) {
  // The job the last frame's change asks for starts before the wait, so that a frame without
  // input waits for it and shows its result, instead of drawing beside it on the same cores.
  update_jobs(doc_, ui_, *jobs_);
  wait_for_events();
  const auto cpu0 = std::chrono::steady_clock::now();
  const double t = now_s();
  const double dt = options_.headless ? 1.0 / 30.0 : std::min(0.1, t - last_time_);
  last_time_ = t;
  for (const std::string& p : std::exchange(dropped_, {})) open_path(p);

  update_editor(doc_, ui_, *jobs_, dt);

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  if (hook) hook(io);
  ImGui::NewFrame();
  draw_menu_bar();
  draw_editor_panels(doc_, ui_);
  draw_dialogs();
  if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) save();
  if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_E, false) && doc_.has_take()) {
    browser_.open(FileBrowser::Mode::kSave, "Export glTF", "export", {".glb"}, "", "clips.glb");
  }
  // A slider moved in this frame: its job starts now and runs while the frame renders.
  update_jobs(doc_, ui_, *jobs_);
  ImGui::Render();

  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.08f, 0.08f, 0.09f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (!screenshot_path_.empty()) {
    glFinish();
    capture(std::exchange(screenshot_path_, ""), std::exchange(screenshot_prefix_, ""));
  }
  const double cpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - cpu0).count();
  frame_s_mean_ = frame_s_mean_ == 0.0 ? cpu : 0.9 * frame_s_mean_ + 0.1 * cpu;
  glfwSwapBuffers(window_);
  tick_autosave(now_s());

  if (glfwWindowShouldClose(window_) && doc_.is_dirty() && !options_.headless && !confirm_close_) {
    confirm_close_ = true;
    glfwSetWindowShouldClose(window_, GLFW_FALSE);
  }
}

void EditorApp::tick_autosave(double now) {
  if (!doc_.has_take() || !doc_.is_dirty()) {
    dirty_since_ = -1.0;
    return;
  }
  if (doc_.revision() != autosave_seen_revision_) {
    autosave_seen_revision_ = doc_.revision();
    if (dirty_since_ < 0.0) dirty_since_ = now;
  }
  if (dirty_since_ >= 0.0 && now - dirty_since_ >= options_.autosave_s &&
      doc_.autosaved_revision() != doc_.revision()) {
    try {
      doc_.set_view_json(ui_view_to_json(ui_));
      if (doc_.autosave()) ++autosaves_;
    } catch (const std::exception& e) {
      fail(std::string("autosave: ") + e.what());
    }
    dirty_since_ = -1.0;
  }
}

bool EditorApp::wait_for_jobs(double timeout_s) {
  frame();  // lets update_editor start a job the document asks for
  const bool idle = jobs_->wait_idle(timeout_s);
  frame();
  return idle;
}

bool EditorApp::settle(double timeout_s, int* frames) {
  const double until = now_s() + timeout_s;
  if (frames != nullptr) *frames = 0;
  if (!wait_for_jobs(timeout_s)) return false;
  while (jobs_->busy() || jobs_->warming()) {
    if (now_s() > until) return false;
    frame();
    if (frames != nullptr) ++*frames;
  }
  return true;
}

void EditorApp::request_screenshot(const std::string& path, const std::string& panel_prefix) {
  screenshot_path_ = path;
  screenshot_prefix_ = panel_prefix;
}

void EditorApp::capture(const std::string& path, const std::string& panel_prefix) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  // GL rows start at the bottom; PNG rows at the top. Opaque alpha.
  std::vector<std::uint8_t> flipped(pixels.size());
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    std::copy_n(&pixels[static_cast<std::size_t>(h - 1 - y) * row], row, &flipped[static_cast<std::size_t>(y) * row]);
  }
  for (std::size_t i = 3; i < flipped.size(); i += 4) flipped[i] = 255;
  if (!stbi_write_png(path.c_str(), w, h, 4, flipped.data(), static_cast<int>(row))) {
    fail("cannot write " + path);
  }
  if (panel_prefix.empty()) return;
  const float sx = static_cast<float>(w) / std::max(1.f, ImGui::GetIO().DisplaySize.x);
  const float sy = static_cast<float>(h) / std::max(1.f, ImGui::GetIO().DisplaySize.y);
  const std::pair<const char*, const char*> panels[] = {
      {kViewportWindow, "viewport"}, {kTimelineWindow, "timeline"}, {kHeatmapWindow, "heatmap"},
      {kEffortWindow, "effort"},     {kParamsWindow, "parameters"}, {kStateMachineWindow, "state-machine"}};
  for (const auto& [title, suffix] : panels) {
    const auto it = ui_.anchors.find(title);
    if (it == ui_.anchors.end()) continue;
    const int x0 = std::clamp(static_cast<int>(it->second.x0 * sx), 0, w - 1);
    const int y0 = std::clamp(static_cast<int>(it->second.y0 * sy), 0, h - 1);
    const int x1 = std::clamp(static_cast<int>(it->second.x1 * sx), x0 + 1, w);
    const int y1 = std::clamp(static_cast<int>(it->second.y1 * sy), y0 + 1, h);
    const std::string file = panel_prefix + "-" + suffix + ".png";
    if (!stbi_write_png(file.c_str(), x1 - x0, y1 - y0, 4,
                        &flipped[static_cast<std::size_t>(y0) * row + static_cast<std::size_t>(x0) * 4],
                        static_cast<int>(row))) {
      fail("cannot write " + file);
    }
  }
}

// [SECTION] Menu bar and dialogs

void EditorApp::draw_menu_bar() {
  if (!ImGui::BeginMainMenuBar()) return;
  ui_.menu_bar_height = ImGui::GetWindowSize().y;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open take...")) {
      browser_.open(FileBrowser::Mode::kOpen, "Open take", "open", take_extensions());
    }
    if (ImGui::MenuItem("Open project...")) {
      browser_.open(FileBrowser::Mode::kOpen, "Open project", "open", kProjectExtensions);
    }
    if (ImGui::BeginMenu("Open recent", !recent_.paths().empty())) {
      for (const std::string& p : recent_.paths()) {
        if (ImGui::MenuItem(p.c_str())) {
          open_path(p);
          break;
        }
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Clear")) recent_.clear();
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Save", "Ctrl+S", false, doc_.has_take())) save();
    if (ImGui::MenuItem("Save as...", nullptr, false, doc_.has_take())) {
      browser_.open(FileBrowser::Mode::kSave, "Save project", "save", kProjectExtensions, "", "project.lsproj");
    }
    if (ImGui::MenuItem("Export glTF...", "Ctrl+E", false, !doc_.clips().empty())) {
      const std::string stem = doc_.project_path().empty() ? fs::path(doc_.take()->path).stem().string()
                                                           : fs::path(doc_.project_path()).stem().string();
      browser_.open(FileBrowser::Mode::kSave, "Export glTF", "export", {".glb"}, "", stem + ".glb");
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) glfwSetWindowShouldClose(window_, GLFW_TRUE);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string undo = doc_.can_undo() ? "Undo " + doc_.undo_label() : "Undo";
    const std::string redo = doc_.can_redo() ? "Redo " + doc_.redo_label() : "Redo";
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, doc_.can_undo())) doc_.undo();
    if (ImGui::MenuItem(redo.c_str(), "Ctrl+Y", false, doc_.can_redo())) doc_.redo();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame the character", "F")) ui_.frame_character = true;
    if (ImGui::MenuItem("Fit the timeline")) {
      ui_.view_start_s = 0.0;
      ui_.view_span_s = 0.0;
    }
    ImGui::MenuItem("Hand trails", nullptr, &ui_.show_trails);
    ImGui::MenuItem("Follow the character", nullptr, &ui_.follow_character);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keyboard shortcuts")) show_shortcuts_ = true;
    ImGui::EndMenu();
  }
  // Right side: document name, dirty mark, recovery note, status.
  std::string doc_name = "no take";
  if (doc_.has_take()) {
    doc_name = doc_.project_path().empty() ? fs::path(doc_.take()->path).filename().string() + " (unsaved project)"
                                           : fs::path(doc_.project_path()).filename().string();
    if (doc_.is_dirty()) doc_name += " *";
  }
  const std::string right = ui_.status.empty() ? doc_name : ui_.status + "   |   " + doc_name;
  const float w = ImGui::CalcTextSize(right.c_str()).x;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20.f, ImGui::GetWindowWidth() - w - 14.f));
  if (doc_.recovered()) {
    ImGui::TextColored(ImVec4(1.f, 0.72f, 0.3f, 1.f), "%s", right.c_str());
  } else {
    ImGui::TextDisabled("%s", right.c_str());
  }
  ImGui::EndMainMenuBar();
}

void EditorApp::draw_dialogs() {
  std::string chosen;
  if (browser_.draw(chosen)) {
    const std::string purpose = browser_.purpose();
    if (purpose == "open") open_path(chosen);
    if (purpose == "save") save_as(fs::path(chosen).has_extension() ? chosen : chosen + ".lsproj");
    if (purpose == "export") export_glb(fs::path(chosen).has_extension() ? chosen : chosen + ".glb");
  }
  if (confirm_close_) {
    ImGui::OpenPopup("Unsaved changes");
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted("The project has unsaved changes.");
      if (ImGui::Button("Save", ImVec2(90, 0))) {
        if (save()) {
          confirm_close_ = false;
          glfwSetWindowShouldClose(window_, GLFW_TRUE);
        }
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Discard", ImVec2(90, 0))) {
        doc_.discard_autosave();
        confirm_close_ = false;
        glfwSetWindowShouldClose(window_, GLFW_TRUE);
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(90, 0))) {
        confirm_close_ = false;
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }
  }
  if (show_shortcuts_) {
    ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f),
                            ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Keyboard shortcuts", &show_shortcuts_, ImGuiWindowFlags_AlwaysAutoResize)) {
      const char* rows[][2] = {{"Space", "play / pause"},
                               {"Left / Right", "step one frame (Shift: one second)"},
                               {"Up / Down", "previous / next segment of the row"},
                               {"A", "accept the selected proposal (or heatmap span) as a clip"},
                               {"R", "reject the selected proposal"},
                               {"Delete", "delete the selected clip"},
                               {"Ctrl+Z / Ctrl+Y", "undo / redo"},
                               {"Ctrl+S", "save the project"},
                               {"Ctrl+E", "export glTF"},
                               {"F", "frame the character"},
                               {"Wheel on the timeline", "zoom (Shift: pan)"}};
      for (const auto& r : rows) {
        ImGui::TextUnformatted(r[0]);
        ImGui::SameLine(190.f);
        ImGui::TextDisabled("%s", r[1]);
      }
    }
    ImGui::End();
  }
}

// [SECTION] Run

int EditorApp::run() {
  if (!options_.screenshot.empty()) {
    const int frames = std::max(2, options_.frames);
    for (int i = 0; i < frames; ++i) frame();
    wait_for_jobs(120.0);
    frame();  // a frame with the results laid out
    request_screenshot(options_.screenshot, options_.panel_prefix);
    frame();
    if (!last_error_.empty() && !doc_.has_take()) return 1;
    std::printf("labanseg-editor: wrote %s\n", options_.screenshot.c_str());
    return 0;
  }
  while (!should_close()) frame();
  if (!doc_.is_dirty()) doc_.discard_autosave();
  return 0;
}

}  // namespace labanseg
