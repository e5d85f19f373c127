// UI tests of labanseg-editor under Xvfb (Mesa llvmpipe): the real window, panels and GL
// renderer, driven by ImGui input for a few frames at a time, checking the document after
// each step. CMU 86_01 (real mocap) is the take.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <GLFW/glfw3.h>
#include <nlohmann/json.hpp>
#include <doctest/doctest.h>
#include <imgui.h>

#include "editor_app.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/effort/synthetic_effort_model.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "test_data.h"
#include "ui_driver.h"

using namespace labanseg;
namespace fs = std::filesystem;

namespace {

// Each test gets its own autosave and config folders (no user state is read or written).
struct Sandbox {
  std::string dir;
  explicit Sandbox(const std::string& name) : dir(test::scratch_dir(name)) {
    setenv("LABANSEG_AUTOSAVE_DIR", (dir + "/autosave").c_str(), 1);
    setenv("LABANSEG_CONFIG_DIR", (dir + "/config").c_str(), 1);
  }
};

EditorOptions options_for(const std::vector<std::string>& inputs, const std::string& project = "") {
  EditorOptions o;
  o.inputs = inputs;
  o.project_path = project;
  o.headless = true;
  o.autosave_s = 1000.0;  // tests autosave on purpose only
  o.model_path = "/nonexistent/effort.lsm";  // the baselines work without a model
  o.method = "velocity";
  return o;
}

std::string take_86() { return test::data_path("cmu86/86_01.amc"); }

// velocity (and lma-paper) at their defaults before the benchmark tuned them
// (docs/benchmark_start.json): tuned on all sources they propose few segments on 86_01, and
// these tests click through proposals.
void busy_baselines(EditorApp& app) {
  app.doc().set_method_param("velocity", "boundary_speed", 1.0);
  app.doc().set_method_param("velocity", "peak_speed", 3.0);
  app.doc().set_method_param("lma-paper", "pruned_speed_threshold", 1.5);
}

int png_width(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  if (h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return -1;
  return (h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19];
}

// The label of the truth span that overlaps [start30, end30] (30 Hz frames) most; "motion"
// when none does.
std::string label_overlapping_most(const std::vector<TruthSpan>& truth, int start30, int end30) {
  std::string label = "motion";
  double best = 0.0;
  for (const TruthSpan& t : truth) {
    const double a = std::max(t.start_s, start30 / 30.0), b = std::min(t.end_s, end30 / 30.0);
    if (b - a > best) {
      best = b - a;
      label = t.label;
    }
  }
  return label;
}

// The merged proposal of `method` whose motion type has the most proposals "accept all" takes
// (at least two), or -1.
int biggest_type_proposal(const EditorDocument& doc, const std::string& method) {
  const auto& merged = doc.proposals(method)->row(kRowMerged)->segments;
  int best = -1;
  std::size_t most = 1;
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const std::size_t n = doc.proposals_of_type(method, kRowMerged, static_cast<int>(i)).size();
    if (n > most) {
      most = n;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// A take open with `o`, its first proposals on screen (an LMA method may take minutes).
struct OpenTake {
  EditorApp app;
  test::UiDriver ui;
  explicit OpenTake(const EditorOptions& o) : app(o), ui(app) {
    REQUIRE(app.wait_for_jobs(300.0));
    ui.frames(2);
  }
};

// For the docs: selects proposal `anchor` ("seg:..."), whose span is `s`, puts the playhead 45 %
// into it, frames the character, moves the mouse away and writes the window to `path` (and
// each panel to PREFIX-<panel>.png when `panel_prefix` is given).
void shoot_with_selection(EditorApp& app, test::UiDriver& ui, const std::string& anchor, const Segment& s,
                          const std::string& path, const std::string& panel_prefix = "") {
  ui.frames(2);
  ui.click(anchor);
  app.ui().playhead_s = (s.start_frame30 + 0.45 * (s.end_frame30 - s.start_frame30)) / 30.0;
  app.ui().frame_character = true;
  ui.move(-1000.f, -1000.f, 3);
  app.request_screenshot(path, panel_prefix);
  ui.frames(1);
  CHECK(png_width(path) == 1600);
}

// 86_01 open with velocity's busy defaults, its first proposals on screen.
struct Velocity86 {
  EditorApp app;
  test::UiDriver ui;
  Velocity86() : app(options_for({take_86()})), ui(app) {
    busy_baselines(app);
    REQUIRE(app.wait_for_jobs());
    ui.frames(2);
  }
};

// The JSON chunk of a .glb (the first chunk after the 12-byte header).
nlohmann::json glb_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(bytes.size() > 20);
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

const Segment& proposal(EditorApp& app, const std::string& limb, int i) {
  return app.doc().proposals("velocity")->row(limb)->segments.at(static_cast<std::size_t>(i));
}

}  // namespace

TEST_CASE("editor UI: select, accept, rename, undo, redo, reject, adjust, save, reopen") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Sandbox box("editor_ui_main");
  const std::string project = box.dir + "/86_01.lsproj";
  std::string saved_name;
  {
    EditorApp app(options_for({take_86()}, project));
    test::UiDriver ui(app);
    REQUIRE(app.doc().has_take());
    REQUIRE(app.wait_for_jobs());
    ui.frames(2);
    REQUIRE(app.doc().proposals("velocity") != nullptr);
    CHECK(app.doc().proposals("velocity")->rows.size() == 3);
    CHECK_FALSE(app.doc().is_dirty());
    busy_baselines(app);  // a parameter change marks the project changed
    REQUIRE(app.wait_for_jobs());
    ui.frames(2);
    for (const char* panel : {kViewportWindow, kTimelineWindow, kHeatmapWindow, kEffortWindow, kParamsWindow,
                              kStateMachineWindow}) {
      CHECK(ui.has(panel));
    }

    // Select the first right-arm proposal on the timeline.
    const Segment first = proposal(app, kRowRightArm, 0);
    ui.click("seg:velocity:right_arm:0");
    CHECK(app.ui().selection.kind == SelectionKind::kProposal);
    CHECK(app.ui().selection.limb == kRowRightArm);
    CHECK(app.ui().selection.index == 0);
    CHECK(app.ui().playhead_s == doctest::Approx(first.start_frame30 / 30.0));

    // A accepts it.
    ui.type("a");
    REQUIRE(app.doc().clips().size() == 1);
    const AcceptedClip clip = app.doc().clips()[0];
    CHECK(clip.start_frame30 == first.start_frame30);
    CHECK(clip.end_frame30 == first.end_frame30);
    CHECK(clip.name == "clip_1");
    CHECK(app.ui().selection.kind == SelectionKind::kClip);
    CHECK(app.doc().is_dirty());
    ui.frames(2);
    CHECK(ui.has("clip:1"));

    // Rename in the selection panel: click the field, type, Enter.
    ui.click("clip_name");
    ui.type("first walk");
    ui.key(ImGuiKey_Enter);
    ui.frames(2);
    CHECK(app.doc().clip(clip.id)->name == "first walk");

    // Undo / redo from the keyboard.
    ui.click(ui.at(kTimelineWindow).x0 + 60.f, ui.at(kTimelineWindow).y1 - 20.f);  // focus away from the field
    ui.key(ImGuiKey_Z, true);
    CHECK(app.doc().clip(clip.id)->name == "clip_1");
    ui.key(ImGuiKey_Y, true);
    CHECK(app.doc().clip(clip.id)->name == "first walk");
    ui.key(ImGuiKey_Z, true);
    ui.key(ImGuiKey_Z, true);
    CHECK(app.doc().clips().empty());
    ui.key(ImGuiKey_Y, true);
    ui.key(ImGuiKey_Y, true);
    REQUIRE(app.doc().clips().size() == 1);
    CHECK(app.doc().clips()[0].name == "first walk");

    // R rejects the second right-arm proposal.
    ui.click("seg:velocity:right_arm:1");
    CHECK(app.ui().selection.index == 1);
    ui.type("r");
    CHECK(app.doc().is_rejected("velocity", kRowRightArm, proposal(app, kRowRightArm, 1)));

    // Drag the clip's end edge to the right: the clip gets longer.
    ui.frames(1);
    const ScreenRect c = ui.at("clip:1");
    ui.drag(c.x1 - 1.f, c.cy(), c.x1 + 40.f, c.cy());
    CHECK(app.doc().clips()[0].end_frame30 > clip.end_frame30);
    CHECK(app.doc().clips()[0].start_frame30 == clip.start_frame30);
    CHECK(app.doc().undo_label() == "Adjust clip");

    // Space plays; arrows step (pausing).
    const double t0 = app.ui().playhead_s;
    ui.key(ImGuiKey_Space);
    CHECK(app.ui().playing);
    ui.frames(3);
    ui.key(ImGuiKey_Space);
    CHECK_FALSE(app.ui().playing);
    const double t1 = app.ui().playhead_s;
    CHECK(t1 != doctest::Approx(t0));
    ui.key(ImGuiKey_RightArrow);
    CHECK(app.ui().playhead_s == doctest::Approx(t1 + 1.0 / 120.0));

    // Ctrl+S saves to the --project file.
    ui.raw_key(GLFW_KEY_S, true);
    REQUIRE(fs::exists(project));
    CHECK_FALSE(app.doc().is_dirty());
    saved_name = app.doc().clips()[0].name;
    // The status line says so; the window title names the project.
    CHECK(app.ui().status.find("Saved") == 0);
  }
  // Reopen: everything is back, including the selection.
  {
    EditorApp app(options_for({project}));
    test::UiDriver ui(app);
    REQUIRE(app.doc().has_take());
    CHECK(app.doc().project_path() == fs::absolute(project).lexically_normal().string());
    REQUIRE(app.doc().clips().size() == 1);
    CHECK(app.doc().clips()[0].name == saved_name);
    CHECK(app.doc().edits().rejected.size() == 1);
    CHECK(app.ui().selection.kind == SelectionKind::kClip);
    CHECK(app.ui().selection.clip_id == 1);
    ui.frames(2);
    CHECK_FALSE(app.doc().recovered());
  }
}

TEST_CASE("editor UI: a parameter change re-segments in the background") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Sandbox box("editor_ui_params");
  EditorApp app(options_for({take_86()}));
  test::UiDriver ui(app);
  REQUIRE(app.wait_for_jobs());
  ui.frames(2);
  const std::uint64_t before = app.doc().params_generation();
  const std::size_t count_before = app.doc().proposals("velocity")->row(kRowMerged)->segments.size();
  // Click near the right end of the boundary_speed slider: a much higher threshold.
  const ScreenRect s = ui.at("param:boundary_speed");
  ui.click(s.x0 + (s.x1 - s.x0) * 0.6f, s.cy());
  CHECK(app.doc().params_generation() > before);
  const double value = app.doc().method_params("velocity").at("boundary_speed");
  CHECK(value > 5.0);
  // Frames go on while the worker runs; the result arrives and matches the new parameter.
  REQUIRE(app.wait_for_jobs());
  ui.frames(1);
  const ProposalSet* set = app.doc().proposals("velocity");
  CHECK(set->params.at("boundary_speed") == doctest::Approx(value));
  CHECK(set->generation == app.doc().params_generation());
  CHECK(set->row(kRowMerged)->segments.size() != count_before);
  CHECK(app.ui().job_error.empty());
  CHECK(app.doc().is_dirty());  // parameters are part of the project

  // Choose another method in the combo: kcs proposals arrive.
  ui.click("method_combo");
  ui.frames(2);
  ui.click("method:kcs");
  CHECK(app.doc().current_method() == "kcs");
  REQUIRE(app.wait_for_jobs());
  CHECK(app.doc().proposals("kcs") != nullptr);
  ui.frames(2);
  CHECK(ui.has("row:velocity:both"));  // the other method keeps a merged row
  CHECK(app.settle(60.0));  // no job and no idle-time work left (kcs has none)
}

TEST_CASE("editor jobs: each job's end is signalled; the idle warm-up waits for two frames and gives way to the next request") {
  // The editor's loop sleeps while a job runs and is woken by on_job_end; after a job the worker
  // warms lma's range caches one slider step up until a request cancels that, but not before
  // the host began two frames after taking the result (the frame that draws it has the cores).
  const auto take = load_take_for_editor(test::source_path("assets/takes/sample.bvh"));
  const auto model =
      std::make_shared<const EffortModel>(read_effort_model_file(test::source_path("assets/models/effort.lsm")));
  std::atomic<int> ends{0};
  SegmentationJobs jobs;
  jobs.set_on_job_end([&] { ++ends; });
  auto signalled = [&](int n) {  // on_job_end runs just after the job stops counting as busy
    for (int i = 0; i < 1000 && ends.load() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return ends.load() == n;
  };
  jobs.request(take, model, "lma", {}, 1);
  REQUIRE(jobs.wait_idle(120.0));
  SegmentationJobs::Result r;
  REQUIRE(jobs.poll(r));
  CHECK(r.ok);
  CHECK(r.generation == 1);
  CHECK(signalled(1));
  auto warm_ups = [&](std::uint64_t n) {
    for (int i = 0; i < 1000 && jobs.warm_ups_started() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return jobs.warm_ups_started();
  };
  jobs.begin_frame();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK(jobs.warm_ups_started() == 0);  // one frame: the one drawing the result
  jobs.begin_frame();
  CHECK(warm_ups(1) == 1);
  jobs.request(take, model, "lma", {{"pruned_speed_threshold", 1.75}}, 2);  // cancels the warm-up
  REQUIRE(jobs.wait_idle(120.0));
  REQUIRE(jobs.poll(r));
  CHECK(r.ok);
  CHECK(r.generation == 2);
  CHECK(r.set.params.at("pruned_speed_threshold") == doctest::Approx(1.75));
  CHECK(signalled(2));
  CHECK_FALSE(jobs.poll(r));  // one result per request
}

TEST_CASE("editor UI: state machine, export, drop a file, screenshot") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Sandbox box("editor_ui_export");
  Velocity86 open;
  EditorApp& app = open.app;
  test::UiDriver& ui = open.ui;
  // Accept three merged proposals that do not overlap.
  const auto& merged = app.doc().proposals("velocity")->row(kRowMerged)->segments;
  int last_end = -1, accepted = 0;
  for (std::size_t i = 0; i < merged.size() && accepted < 3; ++i) {
    if (merged[i].start_frame30 <= last_end) continue;
    ui.click("seg:velocity:both:" + std::to_string(i));
    ui.type("a");
    last_end = merged[i].end_frame30;
    ++accepted;
  }
  REQUIRE(app.doc().clips().size() == 3);
  ui.click("suggest_transitions");
  CHECK(app.doc().edits().state_machine.transitions.size() == 2);
  const StateMachine m = app.doc().state_machine();
  CHECK(m.states.size() == 3);
  CHECK(m.transitions[1].from == 1);
  CHECK(m.transitions[1].to == 2);

  // Delete removes the selected clip and its transitions; undo brings them back.
  ui.click("clip:" + std::to_string(app.doc().clips()[1].id));
  ui.key(ImGuiKey_Delete);
  CHECK(app.doc().clips().size() == 2);
  CHECK(app.doc().edits().state_machine.transitions.empty());
  ui.key(ImGuiKey_Z, true);
  CHECK(app.doc().clips().size() == 3);
  CHECK(app.doc().edits().state_machine.transitions.size() == 2);

  const std::string glb = box.dir + "/clips.glb";
  REQUIRE(app.export_glb(glb));
  std::ifstream in(glb, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  CHECK(std::string(magic, 4) == "glTF");

  const std::string shot = box.dir + "/window.png";
  app.request_screenshot(shot, box.dir + "/panel");
  ui.frames(1);
  CHECK(png_width(shot) == 1600);
  CHECK(png_width(box.dir + "/panel-timeline.png") > 100);
  CHECK(png_width(box.dir + "/panel-state-machine.png") > 100);

  // Dropping a take on the window opens it (the previous work is autosaved first).
  app.drop_files({test::source_path("assets/takes/sample.bvh")});
  ui.frames(1);
  CHECK(app.doc().take()->native_frame_count() == 1549);
  CHECK(app.doc().clips().empty());
  CHECK_FALSE(EditorDocument::find_recovery("", fs::absolute(take_86()).lexically_normal().string()).empty());
  // A file that is not a take: a one-line error, the document stays.
  app.drop_files({box.dir + "/window.png"});
  ui.frames(1);
  CHECK(app.doc().take()->native_frame_count() == 1549);
  CHECK(app.last_error().find("window.png") != std::string::npos);
}

TEST_CASE("editor UI: accept all of one type, name the type, one state per type with its variations") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Sandbox box("editor_ui_types");
  Velocity86 open;
  EditorApp& app = open.app;
  test::UiDriver& ui = open.ui;
  // The take's behaviours are on the timeline.
  REQUIRE(app.doc().behaviours() != nullptr);
  CHECK(app.doc().behaviours()->behaviours.size() >= 2);
  CHECK(ui.has("row:behaviours"));

  const int pick = biggest_type_proposal(app.doc(), "velocity");
  REQUIRE(pick >= 0);
  const std::vector<int> same = app.doc().proposals_of_type("velocity", kRowMerged, pick);
  REQUIRE(same.size() >= 2);
  ui.click("seg:velocity:both:" + std::to_string(pick));
  REQUIRE(app.ui().selection.kind == SelectionKind::kProposal);
  ui.frames(1);
  ui.click("accept_type");  // the selection panel's "Accept all of this type (N)"
  REQUIRE(app.doc().clips().size() == same.size());
  const int type = app.doc().clips()[0].type;
  CHECK(type >= 0);
  for (const AcceptedClip& c : app.doc().clips()) CHECK(c.type == type);
  CHECK(app.doc().undo_label() == "Accept all of type");
  CHECK(app.ui().selection.kind == SelectionKind::kClip);

  // Renaming the selected clip offers to name its type; taking the offer names the others.
  const int renamed = app.ui().selection.clip_id;
  ui.frames(1);
  ui.click("clip_name");
  ui.type("kick");
  ui.key(ImGuiKey_Enter);
  ui.frames(2);
  REQUIRE(app.doc().clip(renamed)->name == "kick");
  REQUIRE(ui.has("name_type"));
  ui.click("name_type");
  CHECK(app.doc().type_name(type) == "kick");
  for (const AcceptedClip& c : app.doc().clips()) CHECK(c.name.rfind("kick", 0) == 0);

  // The state machine panel suggests one state per type: one state, every clip a variation.
  ui.frames(1);
  ui.click("states_by_type");
  REQUIRE(app.doc().edits().state_machine.states_by_type);
  const StateMachine m = app.doc().state_machine();
  REQUIRE(m.states.size() == 1);
  CHECK(m.states[0].name == "kick");
  CHECK(m.states[0].variations.size() == same.size());
  ui.frames(1);
  CHECK(ui.has("state:0"));
  CHECK_FALSE(ui.has("state:1"));
  CHECK(ui.has("order:" + std::to_string(type)));

  // The export carries it: extras with type and variation, the state with its variations.
  const std::string glb = box.dir + "/types.glb";
  REQUIRE(app.export_glb(glb));
  const nlohmann::json gltf = glb_json(glb);
  REQUIRE(gltf["animations"].size() == same.size());
  for (std::size_t k = 0; k < same.size(); ++k) {
    CHECK(gltf["animations"][k]["extras"]["labanseg"]["type"] == type);
    CHECK(gltf["animations"][k]["extras"]["labanseg"]["variation"] == k);
  }
  const nlohmann::json& state = gltf["scenes"][0]["extras"]["labanseg"]["state_machine"]["states"][0];
  CHECK(state["name"] == "kick");
  CHECK(state["variations"].size() == same.size());
  CHECK(state["order"] == "sequence");
}

TEST_CASE("editor UI: heatmap hover and click with an LMA method") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Sandbox box("editor_ui_heatmap");
  // A model with the paper's sizes and random weights: the heatmap's mechanics, not its meaning.
  const std::string model = box.dir + "/synthetic.lsm";
  write_effort_model_file(model, synthetic_effort_model(SyntheticModelShape{}));
  EditorOptions o = options_for({take_86()});
  o.model_path = model;
  o.method = "lma-paper";
  EditorApp app(o);
  busy_baselines(app);
  test::UiDriver ui(app);
  REQUIRE(app.ui().effort_model != nullptr);
  REQUIRE(app.wait_for_jobs(120.0));
  ui.frames(2);
  const ProposalSet* set = app.doc().proposals("lma-paper");
  REQUIRE(set != nullptr);
  REQUIRE(set->heatmaps.size() == 2);
  CHECK_FALSE(set->heatmaps[0].candidate_frames.empty());
  REQUIRE(ui.has("heatmap_image"));
  const ScreenRect h = ui.at("heatmap_image");
  // Just above the diagonal's lower band edge: a segment of about 1.5 s.
  ui.move(h.x0 + (h.x1 - h.x0) * 0.4f, h.y1 - (h.y1 - h.y0) * 0.5f, 2);
  const int a = app.ui().heatmap_hover_a, b = app.ui().heatmap_hover_b;
  CHECK(a >= 0);
  CHECK(b > a);
  ui.click(h.x0 + (h.x1 - h.x0) * 0.4f, h.y1 - (h.y1 - h.y0) * 0.5f);
  const bool in_band = b - a + 1 >= kMinSegmentFrames && b - a + 1 <= kMaxSegmentFrames;
  if (in_band) {
    CHECK(app.ui().selection.kind != SelectionKind::kNone);
    CHECK(app.ui().playing);
    ui.type("a");
    CHECK(app.doc().clips().size() == 1);
  }
  // The LMA proposals carry Effort: selecting one fills the Effort panel's bars.
  if (!set->row(kRowRightArm)->segments.empty()) {
    ui.frames(1);
    ui.click("seg:lma-paper:right_arm:0");
    CHECK(set->row(kRowRightArm)->segments[0].has_effort);
    ui.frames(1);
    CHECK(ui.has("effort_bars"));
  }
}

// Crash safety: a child process runs the editor, makes an edit, autosaves and is killed with
// SIGKILL; the next start on the same take recovers the edit.
TEST_CASE("editor crash: the next start recovers the autosaved work") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const Sandbox box("editor_ui_crash");
  int pipe_fd[2];
  REQUIRE(pipe(pipe_fd) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    close(pipe_fd[0]);
    EditorOptions o = options_for({take_86()});
    o.autosave_s = 0.2;
    EditorApp app(o);
    test::UiDriver ui(app);
    app.wait_for_jobs();
    ui.frames(2);
    ui.click("seg:velocity:both:0");
    ui.type("a");
    ui.click("clip_name");
    ui.type("survives a crash");
    ui.key(ImGuiKey_Enter);
    const auto start = std::chrono::steady_clock::now();
    // Until the latest edit (the rename) is in the autosave file.
    auto saved = [&] { return app.autosave_count() > 0 && app.doc().autosaved_revision() == app.doc().revision(); };
    while (!saved() && std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
      ui.frames(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const char ok = saved() && !app.doc().clips().empty() && app.doc().clips()[0].name == "survives a crash" ? 'y' : 'n';
    (void)!write(pipe_fd[1], &ok, 1);
    for (;;) ui.frames(1);  // the editor keeps running until it is killed
  }
  close(pipe_fd[1]);
  char ok = 0;
  const ssize_t got = read(pipe_fd[0], &ok, 1);
  close(pipe_fd[0]);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(got == 1);
  REQUIRE(ok == 'y');
  CHECK(WIFSIGNALED(status));

  EditorApp app(options_for({take_86()}));
  REQUIRE(app.doc().has_take());
  CHECK(app.doc().recovered());
  CHECK(app.doc().is_dirty());
  REQUIRE(app.doc().clips().size() == 1);
  CHECK(app.doc().clips()[0].name == "survives a crash");
  CHECK(app.ui().status.find("Recovered") == 0);
}

// Not a test: regenerates docs/editor*.png (run `editor_ui_tests --test-case="docs*"` under
// xvfb-run with LABANSEG_DOCS_DIR=docs). Uses assets/models/effort.lsm when it exists, else a
// synthetic model (random weights: the heatmap then shows mechanics, not meaning).
TEST_CASE("docs: editor screenshots") {
  const char* out = std::getenv("LABANSEG_DOCS_DIR");
  if (out == nullptr || !test::have_data("docs screenshots")) return;
  const Sandbox box("editor_docs");
  std::string model = test::source_path("assets/models/effort.lsm");
  if (!fs::exists(model)) {
    model = box.dir + "/synthetic.lsm";
    write_effort_model_file(model, synthetic_effort_model(SyntheticModelShape{}));
    MESSAGE("no trained model: the heatmap uses a synthetic one");
  }
  EditorOptions o = options_for({take_86()});
  o.model_path = model;
  o.method = "lma-paper";
  OpenTake open(o);
  EditorApp& app = open.app;
  EditorDocument& doc = app.doc();
  const std::string method = doc.current_method();
  const ProposalSet* set = doc.proposals(method);
  REQUIRE(set != nullptr);

  // Accept non-overlapping merged proposals, named after the behaviour (86_01.motions.csv
  // classes) they overlap most, as an animator would.
  const auto truth = read_truth_csv(test::data_path("cmu86/86_01.motions.csv"), 120.0);
  const auto& merged = set->row(kRowMerged)->segments;
  int last_end = -1;
  std::map<std::string, int> used;
  for (std::size_t i = 0; i < merged.size() && doc.clips().size() < 7; ++i) {
    const Segment& s = merged[i];
    if (s.start_frame30 <= last_end || s.end_frame30 - s.start_frame30 < 25) continue;
    const std::string label = label_overlapping_most(truth, s.start_frame30, s.end_frame30);
    const int id = doc.accept_proposal(method, kRowMerged, static_cast<int>(i));
    const int n = ++used[label];
    doc.rename_clip(id, n == 1 ? label : label + "_" + std::to_string(n));
    last_end = s.end_frame30;
  }
  doc.suggest_transitions();
  if (doc.edits().state_machine.transitions.size() >= 3) {
    DocumentTransition t = doc.edits().state_machine.transitions[2];
    t.condition = TransitionCondition{ConditionKind::kEffort, "sudden"};
    t.suggested = false;
    doc.set_transition(2, t);
    DocumentTransition back;
    back.from_clip = doc.clips().back().id;
    back.to_clip = doc.clips().front().id;
    back.condition = TransitionCondition{ConditionKind::kEvent, "restart"};
    doc.add_transition(back);
  }
  // Select a right-arm proposal in the middle of the take, playhead inside it.
  const auto& right = set->row(kRowRightArm)->segments;
  REQUIRE_FALSE(right.empty());
  const std::size_t pick = right.size() / 2;
  const std::string dir = out;
  shoot_with_selection(app, open.ui, "seg:" + method + ":right_arm:" + std::to_string(pick), right[pick],
                       dir + "/editor.png", dir + "/editor");
}

// docs/images/editor_types_86_01.png (docs/editor.md, "Motion types and behaviours"): 86_01 with
// the default method, the (up to) two largest motion types of more than one proposal in the
// merged row accepted and named after the 86_01.motions.csv label they overlap most, one state
// per type. Written only when
// LABANSEG_DOCS_DIR is set:
//   LABANSEG_DOCS_DIR=docs xvfb-run -a -s "-screen 0 1600x900x24"
//   build/tests/editor/editor_ui_tests --test-case="docs: editor types*"
TEST_CASE("docs: editor types screenshot") {
  const char* out = std::getenv("LABANSEG_DOCS_DIR");
  if (out == nullptr || !test::have_data("docs types screenshot")) return;
  const Sandbox box("editor_docs_types");
  EditorOptions o = options_for({take_86()});
  o.model_path = test::source_path("assets/models/effort.lsm");
  o.method = "lma";
  OpenTake open(o);
  EditorDocument& doc = open.app.doc();
  const std::string method = doc.current_method();
  const auto& merged = doc.proposals(method)->row(kRowMerged)->segments;
  const auto truth = read_truth_csv(test::data_path("cmu86/86_01.motions.csv"), 120.0);
  for (int round = 0; round < 2; ++round) {
    const int pick = biggest_type_proposal(doc, method);
    if (pick < 0) break;
    const int first_new = doc.edits().next_clip_id;
    REQUIRE(doc.accept_all_of_type(method, kRowMerged, pick) > 0);
    std::map<std::string, int> votes;
    int type = -1;
    for (const AcceptedClip& c : doc.clips()) {
      if (c.id < first_new) continue;
      ++votes[label_overlapping_most(truth, c.start_frame30, c.end_frame30)];
      type = c.type;
    }
    const auto top = std::max_element(votes.begin(), votes.end(),
                                      [](const auto& a, const auto& b) { return a.second < b.second; });
    // Two types of one label get names made unique by their clips and states ("walk_2").
    doc.name_type(type, top != votes.end() ? top->first : "motion");
  }
  doc.suggest_transitions();
  doc.set_states_by_type(true);
  // A proposal of the merged row selected, the playhead inside it.
  const std::size_t pick = merged.size() / 3;
  const std::string dir = std::string(out) + "/images";
  fs::create_directories(dir);
  shoot_with_selection(open.app, open.ui, "seg:" + method + ":both:" + std::to_string(pick), merged[pick],
                       dir + "/editor_types_86_01.png");
}
