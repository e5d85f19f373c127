// The labanseg-editor panels, drawable into any Dear ImGui (1.86) context (issue 10: the
// plugin embeds them in a host's ImGui). They draw an EditorDocument they do not own and
// edit it only through its methods; UI-only state (playhead, selection, camera, timeline
// view) lives in EditorUiState. Long work (re-segmentation) runs on SegmentationJobs' worker
// thread; update_editor() starts jobs and applies their results, never blocking.
//
// A host, each frame, inside its ImGui frame:
//   labanseg::update_editor(doc, ui, jobs);        // pump jobs, playback
//   labanseg::draw_editor_panels(doc, ui);         // every panel (or draw_*_panel one by one)
// The 3D viewport and the heatmap image need an EditorRenderer (the app's OpenGL 3.3 one:
// make_gl_editor_renderer()); with none they say so and the rest works.
//
// Library: labanseg_editor_panels (static; links labanseg::authoring and imgui).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "labanseg/authoring/document/editor_document.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

struct ViewportScene;  // editor/src/app/skeleton_renderer.h

// What draws pixels the panels cannot draw with ImGui alone. Handles are ImTextureID values.
class EditorRenderer {
 public:
  virtual ~EditorRenderer() = default;
  // Renders the 3D scene into an offscreen target of width x height pixels; returns its
  // colour texture (valid until the next call), or nullptr on failure.
  virtual void* render_viewport(const ViewportScene& scene, int width, int height) = 0;
  // Creates or replaces image `slot` with width x height RGBA8 pixels (row-major, top row
  // first); returns its texture.
  virtual void* upload_image(int slot, int width, int height, const std::uint8_t* rgba) = 0;
};

// kSpan: a candidate span picked in the heatmap that no proposal matches (A accepts it as a
// new clip).
enum class SelectionKind : std::uint8_t { kNone, kProposal, kClip, kSpan };

struct EditorSelection {
  SelectionKind kind = SelectionKind::kNone;
  std::string method;  // kProposal
  std::string limb;    // kProposal: kRowRightArm, kRowLeftArm, kRowMerged
  int index = -1;      // kProposal: index in the row
  int clip_id = 0;     // kClip
  int span_start30 = 0, span_end30 = 0;  // kSpan: 30 Hz frames, inclusive
  bool operator==(const EditorSelection& o) const {
    return kind == o.kind && method == o.method && limb == o.limb && index == o.index &&
           clip_id == o.clip_id && span_start30 == o.span_start30 && span_end30 == o.span_end30;
  }
};

// Orbit camera around `target` (metres, Y up).
struct OrbitCamera {
  std::array<float, 3> target{0.f, 1.f, 0.f};
  float yaw_deg = 35.f;     // about +Y, 0 looks along -Z
  float pitch_deg = 15.f;   // above the horizon
  float distance_m = 4.f;
  float fov_deg = 40.f;
};

// A screen rectangle (pixels, ImGui screen space) the panels record for tests and for the
// app's per-panel screenshots: anchors["timeline"], anchors["clip_name"], ...
struct ScreenRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float cx() const { return 0.5f * (x0 + x1); }
  float cy() const { return 0.5f * (y0 + y1); }
};

struct EditorUiState {
  // -- playback (seconds of the take; playhead_s in [0, duration]) -------------------------
  double playhead_s = 0.0;
  bool playing = false;
  double speed = 1.0;
  bool loop_selection = true;  // while playing a selection, wrap to its start at its end

  EditorSelection selection;

  // -- timeline view: [view_start_s, view_start_s + view_span_s]; span 0 = whole take -----
  double view_start_s = 0.0;
  double view_span_s = 0.0;

  // -- viewport ----------------------------------------------------------------------------
  OrbitCamera camera;
  bool frame_character = true;  // request: frame the character on the next viewport draw
  bool show_trails = true;
  bool follow_character = true;  // keep the camera's target over the pelvis while playing

  // -- heatmap -----------------------------------------------------------------------------
  int heatmap_limb = 0;          // 0 right arm, 1 left arm (index into ProposalSet::heatmaps)
  double heatmap_window_s = 8.0; // side of the D(a, b) window shown, seconds

  // -- Effort model (LMA methods) ----------------------------------------------------------
  std::shared_ptr<const EffortModel> effort_model;  // null: LMA methods disabled
  std::string effort_model_message;                 // why it is missing, or its description

  // -- job state (written by update_editor) ------------------------------------------------
  bool job_running = false;
  float job_progress = 0.f;
  std::string job_stage;
  std::string job_error;        // the last job's error, empty when it succeeded
  double last_job_ms = 0.0;     // compute time of the last applied result
  double last_latency_ms = 0.0; // parameter change -> proposals applied, wall time

  // -- misc --------------------------------------------------------------------------------
  EditorRenderer* renderer = nullptr;  // not owned
  bool auto_layout = true;  // tile the panels over the main viewport (the standalone app)
  float menu_bar_height = 0.f;  // space the host's menu bar takes at the top (auto layout)
  std::string status;           // one line shown in the status bar
  std::map<std::string, ScreenRect> anchors;  // filled while drawing
  // Text field buffers kept across frames (ImGui edits them in place).
  std::array<char, 128> clip_name_buffer{};
  int clip_name_buffer_id = 0;
  std::array<char, 64> event_name_buffer{};
  // After a rename of a clip of a motion type: offer to name the type after it (-1: no offer).
  int type_name_offer = -1;
  std::string type_name_offer_name;
  // Timeline edge drag in progress (committed to the document on release).
  int drag_clip_id = 0;
  int drag_edge = 0;  // -1 start, +1 end, 2 whole clip
  int drag_start30 = 0, drag_end30 = 0;
  float drag_grab_x = 0.f;
  // Heatmap hover (frames at 30 Hz; -1 none) for tests and the tooltip.
  int heatmap_hover_a = -1, heatmap_hover_b = -1;
  // Heatmap image cache key.
  std::uint64_t heatmap_cache_key = 0;
  void* heatmap_texture = nullptr;
  // What update_editor last asked SegmentationJobs for (a new take or generation asks again).
  const LoadedTake* requested_take = nullptr;
  std::uint64_t requested_generation = ~std::uint64_t(0);
  // Time of the last parameter change not yet answered (steady clock seconds; < 0 none).
  double pending_change_time_s = -1.0;
};

// Runs compute_proposals on one worker thread. A new request cancels the running one (the
// newest parameters win). Results are collected by poll() on the UI thread.
class SegmentationJobs {
 public:
  SegmentationJobs();
  ~SegmentationJobs();  // cancels and joins
  SegmentationJobs(const SegmentationJobs&) = delete;
  SegmentationJobs& operator=(const SegmentationJobs&) = delete;

  void request(std::shared_ptr<const LoadedTake> take, std::shared_ptr<const EffortModel> model,
               const std::string& method, const MethodParams& params, std::uint64_t generation);
  // A finished result (true) or an error message (false, `error` set); nothing when idle.
  struct Result {
    bool ok = false;
    ProposalSet set;
    std::string error;
    std::uint64_t generation = 0;
  };
  bool poll(Result& out);
  bool busy() const;
  float progress() const { return progress_.load(); }
  std::string stage() const;
  // Blocks until no job is queued or running (tests, --screenshot); false after `timeout_s`.
  bool wait_idle(double timeout_s);
  // Called on the worker thread after each job ends (a result to poll, or a cancelled job):
  // the editor wakes its event loop with it. Set it before the first request.
  void set_on_job_end(std::function<void()> fn);
  // The host calls it once a frame (update_editor does). After a result, the worker prepares
  // lma's next slider steps (warm_proposals: the analyses around the threshold, the range
  // features one step up) in idle time; it starts two frames after the one that took the
  // result, so that the frame drawing it has the cores.
  void begin_frame();
  // How many of those warm-ups have started (tests), and whether one is due or running.
  std::uint64_t warm_ups_started() const;
  bool warming() const;

 private:
  struct Request {
    std::shared_ptr<const LoadedTake> take;
    std::shared_ptr<const EffortModel> model;
    std::string method;
    MethodParams params;
    std::uint64_t generation = 0;
  };
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool has_request_ = false, running_ = false, quit_ = false;
  bool warming_ = false;  // after a job: warm_proposals() for the next slider step (cancellable)
  std::uint64_t frames_ = 0;        // begin_frame() calls
  std::uint64_t taken_frame_ = 0;   // frames_ when poll() last handed out a result
  std::uint64_t warm_ups_ = 0;
  Request pending_;
  std::vector<Result> done_;
  std::atomic<bool> cancel_{false};
  std::atomic<float> progress_{0.f};
  std::string stage_;
  std::function<void()> on_job_end_;
  std::thread worker_;
};

// Once a frame, before drawing: starts a job when the current method or its parameters changed
// since the proposals on show (or none exist), applies finished results, advances playback by
// `dt_s` seconds, tells `jobs` a frame began. Never blocks.
void update_editor(EditorDocument& doc, EditorUiState& ui, SegmentationJobs& jobs, double dt_s);
// update_editor's job half alone: applies finished results and starts the job a change asks
// for. A host that waits for events between frames calls it before waiting, so that a job
// asked for by the last frame is already running (and its end can wake the wait).
void update_jobs(EditorDocument& doc, EditorUiState& ui, SegmentationJobs& jobs);

// Every panel; with ui.auto_layout they are tiled over the main viewport below
// ui.menu_bar_height, else each is a normal ImGui window the host places.
void draw_editor_panels(EditorDocument& doc, EditorUiState& ui);
void draw_viewport_panel(EditorDocument& doc, EditorUiState& ui);
void draw_timeline_panel(EditorDocument& doc, EditorUiState& ui);
void draw_heatmap_panel(EditorDocument& doc, EditorUiState& ui);
void draw_effort_panel(EditorDocument& doc, EditorUiState& ui);
void draw_params_panel(EditorDocument& doc, EditorUiState& ui);
void draw_state_machine_panel(EditorDocument& doc, EditorUiState& ui);
// The keyboard shortcuts (space, A, R, arrows, Delete, Ctrl+Z/Y) when no text field is active.
void handle_editor_shortcuts(EditorDocument& doc, EditorUiState& ui);

// Window titles of the panels (also the keys of per-panel screenshots).
constexpr const char* kViewportWindow = "Viewport";
constexpr const char* kTimelineWindow = "Timeline";
constexpr const char* kHeatmapWindow = "Heatmap";
constexpr const char* kEffortWindow = "Effort";
constexpr const char* kParamsWindow = "Parameters";
constexpr const char* kStateMachineWindow = "State machine";

// The UI state a project stores (playhead, selection, timeline view, camera, heatmap limb)
// as JSON text, and back (unknown or malformed fields are ignored).
std::string ui_view_to_json(const EditorUiState& ui);
void ui_view_from_json(const std::string& text, EditorUiState& ui);

}  // namespace labanseg
