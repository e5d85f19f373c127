// The editor's document model (editor_document.h): proposals per arm and merged (the merged
// row is exactly the method's own output), edits with undo/redo, the state machine it
// exports, project save/reopen, malformed projects, autosave and recovery. On the project's
// synthetic sample take (known motions) and on CMU 86_01.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "labanseg/authoring/document/editor_document.h"
#include "labanseg/authoring/effort/effort_model_builder.h"
#include "labanseg/authoring/effort/synthetic_effort_model.h"
#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/truth_csv.h"
#include "labanseg/authoring/segmentation/lma_segmenter.h"
#include "editor_take_fixture.h"
#include "test_data.h"

using namespace labanseg;
namespace fs = std::filesystem;

namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A document on the sample take with velocity proposals.
EditorDocument velocity_document() {
  EditorDocument doc;
  doc.reset(test::sample_editor_take());
  doc.set_current_method("velocity");
  ProposalSet set = compute_proposals(*doc.take(), nullptr, "velocity", {});
  set.generation = doc.params_generation();
  REQUIRE(doc.set_proposals(std::move(set)));
  return doc;
}

bool same_segments(const std::vector<Segment>& a, const std::vector<Segment>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].start_frame30 != b[i].start_frame30 || a[i].end_frame30 != b[i].end_frame30 || a[i].limb != b[i].limb) {
      return false;
    }
  }
  return true;
}

// The sample's first n frames.
std::shared_ptr<const LoadedTake> shortened_sample(int n) {
  auto shortened = std::make_shared<LoadedTake>();
  shortened->path = test::sample_editor_take()->path;
  shortened->take = test::sample_editor_take()->take;
  shortened->take.frame_count = n;
  shortened->take.local.resize(static_cast<std::size_t>(n) * shortened->take.skeleton.joints.size());
  shortened->roles = test::sample_editor_take()->roles;
  shortened->tracks = make_body_tracks(shortened->take, shortened->roles);
  shortened->world = forward_kinematics(shortened->take);
  return shortened;
}

struct AutosaveDir {
  explicit AutosaveDir(const std::string& dir) { setenv("LABANSEG_AUTOSAVE_DIR", dir.c_str(), 1); }
  ~AutosaveDir() { unsetenv("LABANSEG_AUTOSAVE_DIR"); }
};

}  // namespace

TEST_CASE("editor document: proposals per arm, merged row = the method's own output") {
  const auto take = test::sample_editor_take();
  CHECK(take->native_fps() == doctest::Approx(30.0));
  CHECK(take->native_frame_count() == 1549);
  CHECK(take->frame30_count() == 1549);
  CHECK(take->world.frame_count == 1549);

  const ProposalSet set = compute_proposals(*take, nullptr, "velocity", {{"boundary_speed", 1.2}});
  REQUIRE(set.rows.size() == 3);
  CHECK(set.rows[0].limb == kRowRightArm);
  CHECK(set.rows[1].limb == kRowLeftArm);
  CHECK(set.rows[2].limb == kRowMerged);
  CHECK(set.heatmaps.empty());
  CHECK(set.params.at("boundary_speed") == doctest::Approx(1.2));
  CHECK(set.compute_ms > 0.0);
  for (const Segment& s : set.rows[0].segments) CHECK(s.limb == "right_arm");
  for (const Segment& s : set.rows[1].segments) CHECK(s.limb == "left_arm");

  // Merged row: exactly `labanseg segment --method velocity`'s segments.
  const auto m = make_method("velocity");
  SegmentationInput in;
  in.take = &take->take;
  in.tracks = &take->tracks;
  const std::vector<Segment> direct = m->segment(in, resolve_params(*m, {{"boundary_speed", 1.2}}));
  CHECK(same_segments(set.rows[2].segments, direct));
  // Per arm: the method restricted to that arm.
  const std::vector<Segment> right = m->segment(in, resolve_params(*m, {{"boundary_speed", 1.2}, {"arm", 1.0}}));
  CHECK(same_segments(set.rows[0].segments, right));

  // The sample's scripted motions (known spans): velocity finds a boundary near most of them.
  const auto truth = read_truth_csv(test::source_path("assets/takes/sample.truth.csv"), 30.0);
  REQUIRE(truth.size() == 22);
  int near = 0;
  for (const TruthSpan& t : truth) {
    for (const Segment& s : set.rows[2].segments) {
      if (std::abs(s.start_frame30 - t.start_frame) <= 15) {
        ++near;
        break;
      }
    }
  }
  CHECK(near >= 11);

  // An arm restriction keeps one arm row and the merged row.
  const ProposalSet right_only = compute_proposals(*take, nullptr, "velocity", {{"arm", 1.0}});
  REQUIRE(right_only.rows.size() == 2);
  CHECK(right_only.rows[0].limb == kRowRightArm);
  CHECK(right_only.rows[1].limb == kRowMerged);
}

TEST_CASE("editor document: LMA proposals per arm and merged = the method's own, with heatmaps") {
  // The sample's first 400 frames (13 s) and a model of the paper's sizes (random weights):
  // the editor's per-arm analyses must give exactly `labanseg segment --method lma-paper`.
  const std::shared_ptr<const LoadedTake> shortened = shortened_sample(400);
  const EffortModel model = load_synthetic_effort_model(SyntheticModelShape{});

  const ProposalSet set = compute_proposals(*shortened, &model, "lma-paper", {{"sigma_frames", 3.0}});
  REQUIRE(set.rows.size() == 3);
  REQUIRE(set.heatmaps.size() == 2);
  CHECK(set.heatmaps[0].limb == Limb::kRightArm);
  CHECK(set.heatmaps[1].limb == Limb::kLeftArm);
  CHECK_FALSE(set.heatmaps[0].dense);
  CHECK_FALSE(set.heatmaps[0].candidate_frames.empty());
  CHECK(set.heatmaps[0].band.frames() == shortened->frame30_count());
  const auto m = make_method("lma-paper");
  SegmentationInput in;
  in.take = &shortened->take;
  in.tracks = &shortened->tracks;
  in.effort_model = &model;
  const MethodParams p = resolve_params(*m, {{"sigma_frames", 3.0}});
  CHECK(same_segments(set.rows[2].segments, m->segment(in, p)));
  MethodParams left = p;
  left["arm"] = 2.0;
  CHECK(same_segments(set.rows[1].segments, m->segment(in, left)));
  for (const Segment& s : set.rows[0].segments) CHECK(s.has_effort);
  // Every proposal of an arm is a cell its heatmap evaluated.
  for (const Segment& s : set.rows[0].segments) CHECK(std::isfinite(set.heatmaps[0].band.at(s.start_frame30, s.end_frame30)));
}

TEST_CASE("editor document: warm_proposals analyses the thresholds around the slider and fills lma's range caches; a slider step later gives the method's own") {
  // The idle-time work after a job (segmentation_jobs.cpp): the limb analyses where the
  // speed-threshold slider moves a limb's boundaries within one step, then the range features
  // one step up. The proposals there must be exactly a fresh method's.
  const std::shared_ptr<const LoadedTake> take = shortened_sample(600);
  const EffortModel model = read_effort_model_file(test::source_path("assets/models/effort.lsm"));
  compute_proposals(*take, &model, "lma", {});
  std::atomic<bool> cancel{true};
  const WarmedWork none = warm_proposals(*take, &model, "lma", {}, &cancel);
  CHECK(none.analyses == 0);
  CHECK(none.ranges == 0);
  const WarmedWork warmed = warm_proposals(*take, &model, "lma", {});
  MESSAGE("analyses around the threshold: " << warmed.analyses << ", ranges one slider step up: " << warmed.ranges);
  CHECK(warmed.analyses > 0);
  CHECK(warmed.analyses <= 4 * kSpeculatedPerLimb);  // four limbs at most
  const WarmedWork again = warm_proposals(*take, &model, "lma", {});  // all there now
  CHECK(again.analyses == 0);
  CHECK(again.ranges == 0);
  CHECK(warm_proposals(*take, &model, "velocity", {}).analyses == 0);
  CHECK(warm_proposals(*take, &model, "lma", {{"dense", 1.0}}).ranges == 0);

  const MethodParams moved = {{"pruned_speed_threshold", 1.75}};
  const ProposalSet set = compute_proposals(*take, &model, "lma", moved);
  REQUIRE(set.rows.size() == 3);
  const auto fresh = make_method("lma");  // its own caches, none warmed
  SegmentationInput in;
  in.take = &take->take;
  in.tracks = &take->tracks;
  in.effort_model = &model;
  const std::vector<Segment> own = fresh->segment(in, resolve_params(*fresh, moved));
  CHECK(same_segments(set.rows[2].segments, own));
  REQUIRE(set.rows[2].segments.size() == own.size());
  for (std::size_t i = 0; i < own.size(); ++i) CHECK(set.rows[2].segments[i].effort == own[i].effort);
}

TEST_CASE("editor document: compute_proposals refuses clearly and can be cancelled") {
  const auto take = test::sample_editor_take();
  CHECK_THROWS_WITH_AS(compute_proposals(*take, nullptr, "nope", {}), doctest::Contains("unknown method 'nope'"),
                       InputError);
  CHECK_THROWS_WITH_AS(compute_proposals(*take, nullptr, "lma-paper", {}), doctest::Contains("Effort model"),
                       InputError);
  CHECK_THROWS_WITH_AS(compute_proposals(*take, nullptr, "velocity", {{"boundary_speed", -5.0}}),
                       doctest::Contains("outside"), InputError);
  std::atomic<bool> cancel{true};
  const ProposalSet none = compute_proposals(*take, nullptr, "velocity", {}, {}, &cancel);
  CHECK(none.method == "velocity");
  CHECK(none.rows.empty());
  // Progress reaches 1.
  float last = -1.f;
  compute_proposals(*take, nullptr, "kcs", {}, [&](float f, const char*) { last = f; });
  CHECK(last == doctest::Approx(1.f));
}

TEST_CASE("editor document: accept, rename, adjust, reject, delete; undo and redo each step") {
  EditorDocument doc = velocity_document();
  const ProposalRow* right = doc.proposals("velocity")->row(kRowRightArm);
  REQUIRE(right != nullptr);
  REQUIRE(right->segments.size() >= 3);
  const Segment s0 = right->segments[0], s2 = right->segments[2];
  CHECK_FALSE(doc.is_dirty());  // proposals are recomputable: they do not dirty the document
  CHECK_FALSE(doc.can_undo());

  const int a = doc.accept_proposal("velocity", kRowRightArm, 2);
  const int b = doc.accept_proposal("velocity", kRowRightArm, 0);
  REQUIRE(a == 1);
  REQUIRE(b == 2);
  CHECK(doc.accept_proposal("velocity", kRowRightArm, 999) == 0);
  CHECK(doc.accept_proposal("kcs", kRowRightArm, 0) == 0);
  REQUIRE(doc.clips().size() == 2);
  // Clips are kept in take order.
  CHECK(doc.clips()[0].id == b);
  CHECK(doc.clips()[0].start_frame30 == s0.start_frame30);
  CHECK(doc.clips()[1].end_frame30 == s2.end_frame30);
  CHECK(doc.clip(a)->name == "clip_1");
  CHECK(doc.clip(a)->method == "velocity");
  CHECK(doc.clip(a)->limb == kRowRightArm);

  CHECK(doc.rename_clip(a, "  wave "));
  CHECK(doc.clip(a)->name == "wave");
  CHECK_FALSE(doc.rename_clip(b, "wave"));  // names are unique
  CHECK_FALSE(doc.rename_clip(b, "   "));
  CHECK_FALSE(doc.rename_clip(a, "wave"));  // no change, no undo step
  CHECK(doc.undo_label() == "Rename clip");

  CHECK(doc.set_clip_bounds(b, s0.start_frame30 - 3, s0.end_frame30 + 4));
  CHECK(doc.clip(b)->start_frame30 == std::max(0, s0.start_frame30 - 3));
  CHECK_FALSE(doc.set_clip_bounds(b, 50, 50));  // at least two frames
  CHECK(doc.set_clip_bounds(b, -10, 100000));   // clamped to the take
  CHECK(doc.clip(b)->start_frame30 == 0);
  CHECK(doc.clip(b)->end_frame30 == doc.take()->frame30_count() - 1);

  CHECK(doc.reject_proposal("velocity", kRowRightArm, 1));
  CHECK(doc.is_rejected("velocity", kRowRightArm, right->segments[1]));
  CHECK_FALSE(doc.reject_proposal("velocity", kRowRightArm, 1));
  CHECK(doc.unreject_proposal("velocity", kRowRightArm, 1));
  CHECK_FALSE(doc.is_rejected("velocity", kRowRightArm, right->segments[1]));

  CHECK(doc.suggest_transitions() == 1);
  REQUIRE(doc.edits().state_machine.transitions.size() == 1);
  CHECK(doc.remove_clip(a));
  CHECK(doc.clips().size() == 1);
  CHECK(doc.edits().state_machine.transitions.empty());  // its transitions went with it

  // Undo walks back through every step, redo forward again.
  CHECK(doc.undo_label() == "Delete clip");
  CHECK(doc.undo());
  CHECK(doc.clips().size() == 2);
  CHECK(doc.edits().state_machine.transitions.size() == 1);
  CHECK(doc.undo());  // suggest
  CHECK(doc.edits().state_machine.transitions.empty());
  CHECK(doc.undo());  // unreject
  CHECK(doc.is_rejected("velocity", kRowRightArm, right->segments[1]));
  CHECK(doc.undo());  // reject
  CHECK(doc.undo());  // clamp
  CHECK(doc.undo());  // adjust
  CHECK(doc.clip(b)->start_frame30 == s0.start_frame30);
  CHECK(doc.undo());  // rename
  CHECK(doc.clip(a)->name == "clip_1");
  CHECK(doc.undo());
  CHECK(doc.undo());
  CHECK(doc.clips().empty());
  CHECK_FALSE(doc.undo());
  CHECK(doc.redo());
  CHECK(doc.redo());
  CHECK(doc.redo());
  CHECK(doc.clip(a)->name == "wave");
  CHECK(doc.redo_label() == "Adjust clip");
  // A new edit drops the redo history.
  CHECK(doc.rename_clip(b, "punch"));
  CHECK_FALSE(doc.can_redo());
  // Ids are never reused.
  CHECK(doc.add_clip(10, 40) == 3);
  CHECK(doc.clip(3)->method == "manual");
}

TEST_CASE("editor document: the undo history is bounded") {
  EditorDocument doc = velocity_document();
  const int id = doc.accept_proposal("velocity", kRowMerged, 0);
  for (int i = 0; i < 300; ++i) REQUIRE(doc.rename_clip(id, "n" + std::to_string(i)));
  int undone = 0;
  while (doc.undo()) ++undone;
  CHECK(undone == static_cast<int>(EditorDocument::kMaxUndoSteps));
  CHECK(doc.clip(id) != nullptr);  // the accept fell off the history
}

TEST_CASE("editor document: state machine from clips, transitions and export shape") {
  EditorDocument doc = velocity_document();
  const ProposalRow* merged = doc.proposals("velocity")->row(kRowMerged);
  REQUIRE(merged->segments.size() >= 3);
  const int c3 = doc.accept_proposal("velocity", kRowMerged, 2);
  const int c1 = doc.accept_proposal("velocity", kRowMerged, 0);
  const int c2 = doc.accept_proposal("velocity", kRowMerged, 1);
  REQUIRE(doc.rename_clip(c1, "reach"));
  REQUIRE(doc.rename_clip(c2, "punch"));
  REQUIRE(doc.rename_clip(c3, "wave"));
  CHECK(doc.suggest_transitions() == 2);  // reach -> punch -> wave, in take order
  CHECK(doc.suggest_transitions() == 0);  // nothing new
  DocumentTransition t;
  t.from_clip = c3;
  t.to_clip = c1;
  t.condition = TransitionCondition{ConditionKind::kEffort, "sudden"};
  CHECK(doc.add_transition(t));
  DocumentTransition bad = t;
  bad.to_clip = 99;
  CHECK_FALSE(doc.add_transition(bad));
  CHECK(doc.set_entry_clip(c2));
  CHECK_FALSE(doc.set_entry_clip(99));

  const StateMachine m = doc.state_machine();
  REQUIRE(m.states.size() == 3);
  CHECK(m.states[0].name == "reach");
  CHECK(m.states[1].name == "punch");
  CHECK(m.states[2].name == "wave");
  CHECK(m.states[2].clip == 2);
  CHECK(m.initial == 1);
  REQUIRE(m.transitions.size() == 3);
  CHECK(m.transitions[0].from == 0);
  CHECK(m.transitions[0].to == 1);
  CHECK(m.transitions[0].condition.kind == ConditionKind::kOnEnd);
  CHECK(m.transitions[2].from == 2);
  CHECK(m.transitions[2].to == 0);
  CHECK(m.transitions[2].condition.value == "sudden");
  CHECK_NOTHROW(validate_state_machine(m, 3, "test"));

  // A hand-made edit survives a new suggestion; suggested ones are replaced.
  DocumentTransition edited = doc.edits().state_machine.transitions[0];
  edited.condition = TransitionCondition{ConditionKind::kEvent, "jump"};
  edited.suggested = false;
  CHECK(doc.set_transition(0, edited));
  CHECK(doc.suggest_transitions() == 0);
  CHECK(doc.edits().state_machine.transitions.size() == 3);
  CHECK(doc.remove_transition(0));
  CHECK_FALSE(doc.remove_transition(7));
}

TEST_CASE("editor document: project save and reopen restore everything; the take is untouched") {
  const std::string dir = test::scratch_dir("editor_document_project");
  const AutosaveDir autosaves(dir + "/autosave");
  const std::string take_path = test::source_path("assets/takes/sample.bvh");
  const std::string take_before = file_text(take_path);
  const auto take_time = fs::last_write_time(take_path);

  EditorDocument doc = velocity_document();
  doc.set_method_param("velocity", "boundary_speed", 1.25);
  const int a = doc.accept_proposal("velocity", kRowLeftArm, 1);
  const int b = doc.accept_proposal("velocity", kRowMerged, 3);
  REQUIRE(doc.rename_clip(a, "left wave"));
  REQUIRE(doc.set_clip_bounds(b, doc.clip(b)->start_frame30 + 2, doc.clip(b)->end_frame30 + 5));
  REQUIRE(doc.reject_proposal("velocity", kRowRightArm, 0));
  REQUIRE(doc.suggest_transitions() == 1);
  DocumentTransition t;
  t.from_clip = b;
  t.to_clip = a;
  t.condition = TransitionCondition{ConditionKind::kEvent, "jump"};
  REQUIRE(doc.add_transition(t));
  REQUIRE(doc.set_entry_clip(b));
  doc.set_view_json(R"({"playhead_s": 12.5, "selection": {"kind": "clip", "clip_id": 2}})");
  CHECK(doc.is_dirty());

  const std::string project = dir + "/take.lsproj";
  doc.save_project(project);
  CHECK_FALSE(doc.is_dirty());
  CHECK(doc.project_path() == fs::absolute(project).lexically_normal().string());

  const EditorDocument back = EditorDocument::open_project(project);
  CHECK_FALSE(back.is_dirty());
  CHECK_FALSE(back.can_undo());
  CHECK(back.take()->native_frame_count() == 1549);
  CHECK(back.current_method() == "velocity");
  CHECK(back.method_params("velocity").at("boundary_speed") == doctest::Approx(1.25));
  REQUIRE(back.clips().size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(back.clips()[i].id == doc.clips()[i].id);
    CHECK(back.clips()[i].name == doc.clips()[i].name);
    CHECK(back.clips()[i].start_frame30 == doc.clips()[i].start_frame30);
    CHECK(back.clips()[i].end_frame30 == doc.clips()[i].end_frame30);
    CHECK(back.clips()[i].limb == doc.clips()[i].limb);
  }
  CHECK(back.edits().rejected == doc.edits().rejected);
  CHECK(back.edits().state_machine.transitions == doc.edits().state_machine.transitions);
  CHECK(back.edits().state_machine.entry_clip == b);
  CHECK(back.edits().next_clip_id == 3);
  REQUIRE(back.proposals("velocity") != nullptr);
  CHECK(same_segments(back.proposals("velocity")->row(kRowMerged)->segments,
                      doc.proposals("velocity")->row(kRowMerged)->segments));
  CHECK(back.view_json().find("12.5") != std::string::npos);
  // Saving what was read gives the same file.
  CHECK(back.to_project_json(project) == file_text(project));

  // The take file was only read.
  CHECK(file_text(take_path) == take_before);
  CHECK(fs::last_write_time(take_path) == take_time);

  // Moving the project and the take together: the relative path finds it.
  const std::string moved = dir + "/moved";
  fs::create_directories(moved + "/takes");
  fs::copy_file(take_path, moved + "/takes/sample.bvh");
  std::string text = file_text(project);
  const std::string abs = fs::absolute(take_path).lexically_normal().string();
  text.replace(text.find(abs), abs.size(), "/nonexistent/sample.bvh");
  const std::string rel = fs::path(abs).lexically_relative(fs::absolute(dir)).string();
  text.replace(text.find(rel), rel.size(), "takes/sample.bvh");
  write_text(moved + "/p.lsproj", text);
  const EditorDocument relocated = EditorDocument::open_project(moved + "/p.lsproj");
  CHECK(relocated.take()->path == fs::path(moved + "/takes/sample.bvh").lexically_normal().string());
  CHECK(relocated.clips().size() == 2);
}

TEST_CASE("editor document: malformed projects give one-line errors naming the field") {
  const std::string dir = test::scratch_dir("editor_document_bad");
  EditorDocument doc = velocity_document();
  doc.accept_proposal("velocity", kRowMerged, 0);
  const std::string good = doc.to_project_json(dir + "/p.lsproj");
  auto fails_with = [&](const std::string& text, const std::string& expected) {
    write_text(dir + "/p.lsproj", text);
    try {
      EditorDocument::open_project(dir + "/p.lsproj");
      FAIL("expected an error containing " << expected);
    } catch (const InputError& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(what.find(dir + "/p.lsproj") == 0);
      CHECK(what.find(expected) != std::string::npos);
      CHECK(what.find('\n') == std::string::npos);
    }
  };
  auto edited = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = nlohmann::json::parse(good);
    change(j);
    return j.dump(1);
  };
  using nlohmann::json;
  fails_with("{\"format\": ", "byte");
  fails_with("[]", "expected an object");
  fails_with(edited([](json& j) { j["format"] = "something-else"; }), "format");
  fails_with(edited([](json& j) { j["version"] = 7; }), "version 7");
  fails_with(edited([](json& j) { j.erase("clips"); }), "missing field 'clips'");
  fails_with(edited([](json& j) { j["clips"][0]["name"] = 5; }), "clips[0].name: expected a string");
  fails_with(edited([](json& j) { j["clips"][0]["end_frame30"] = 999999; }), "clips[0]: bounds");
  fails_with(edited([](json& j) { j["take"]["path"] = "/nonexistent/x.bvh"; j["take"]["relative"] = ""; }),
             "cannot open the project's take");
  fails_with(edited([](json& j) {
               j["state_machine"]["transitions"] = json::array({{{"from", 1}, {"to", 42}, {"condition", "on_end"}}});
             }),
             "state_machine.transitions[0]");
  fails_with(edited([](json& j) {
               j["state_machine"]["transitions"] = json::array({{{"from", 1}, {"to", 1}, {"condition", "maybe"}}});
             }),
             "expected on_end, effort or event");
  fails_with(edited([](json& j) { j["proposals"][0]["rows"][0]["segments"] = 3; }), "proposals[0].rows[0].segments");
  CHECK_THROWS_AS(EditorDocument::open_project(dir + "/missing.lsproj"), InputError);
}

TEST_CASE("editor document: autosave and recovery after a crash") {
  const std::string dir = test::scratch_dir("editor_document_autosave");
  const AutosaveDir autosaves(dir + "/autosave");
  const std::string take_path = fs::absolute(test::source_path("assets/takes/sample.bvh")).lexically_normal().string();

  // Untitled document: autosaves beside the user's state, named after the take.
  {
    EditorDocument doc = velocity_document();
    CHECK(EditorDocument::find_recovery("", take_path).empty());
    const int id = doc.accept_proposal("velocity", kRowMerged, 1);
    REQUIRE(doc.rename_clip(id, "recover me"));
    CHECK(doc.autosave_path().find(dir + "/autosave/untitled-") == 0);
    CHECK(doc.autosave());
    CHECK_FALSE(doc.autosave());  // nothing new
    CHECK(fs::exists(doc.autosave_path()));
    // ... the process dies here without saving.
  }
  const std::string found = EditorDocument::find_recovery("", take_path);
  REQUIRE_FALSE(found.empty());
  EditorDocument rec = EditorDocument::recover(found);
  CHECK(rec.recovered());
  CHECK(rec.is_dirty());
  REQUIRE(rec.clips().size() == 1);
  CHECK(rec.clips()[0].name == "recover me");
  CHECK(rec.project_path().empty());
  // Saving it as a project clears the untitled autosave.
  const std::string project = dir + "/work.lsproj";
  rec.save_project(project);
  CHECK_FALSE(rec.recovered());
  CHECK(EditorDocument::find_recovery("", take_path).empty());

  // A saved project: the autosave sits beside it and wins only while newer than the project.
  EditorDocument doc = EditorDocument::open_project(project);
  CHECK(EditorDocument::find_recovery(project, "").empty());
  REQUIRE(doc.rename_clip(doc.clips()[0].id, "renamed after save"));
  CHECK(doc.autosave_path() == fs::absolute(project).string() + ".autosave");
  CHECK(doc.autosave());
  CHECK(EditorDocument::find_recovery(project, "") == doc.autosave_path());
  EditorDocument rec2 = EditorDocument::recover(doc.autosave_path());
  CHECK(rec2.project_path() == fs::absolute(project).lexically_normal().string());
  CHECK(rec2.clips()[0].name == "renamed after save");
  // The project on disk still has the saved name: the autosave never replaces it.
  CHECK(EditorDocument::open_project(project).clips()[0].name == "recover me");
  doc.save_project(project);
  CHECK_FALSE(fs::exists(project + ".autosave"));
  CHECK(EditorDocument::find_recovery(project, "").empty());
}

TEST_CASE("editor document: CMU 86_01 in native and classifier frames") {
  LABANSEG_REQUIRE_SHARED_DATA();
  const auto take = load_take_for_editor(test::data_path("cmu86/86_01.amc"));
  CHECK(take->native_frame_count() == 4579);
  CHECK(take->native_fps() == doctest::Approx(120.0));
  CHECK(take->frame30_count() == doctest::Approx(4579 / 4.0).epsilon(0.01));
  CHECK(take->world.joint_count == take->take.skeleton.joint_count());
  // 10 s is 30 Hz frame 300 and native frame 1200 (0-based).
  CHECK(take->frame30_at(10.0) == 300);
  CHECK(take->native_frame(300) == 1200);
  CHECK(take->native_frame(-5) == 0);
  // The last 30 Hz frame maps to a native frame within one 30 Hz step of the end.
  CHECK(take->native_frame(1 << 20) == take->native_frame(take->frame30_count() - 1));
  CHECK(take->native_frame(1 << 20) >= 4575);
  CHECK(take->native_frame(1 << 20) <= 4578);

  EditorDocument doc;
  doc.reset(take);
  // velocity at its defaults before the benchmark (docs/benchmark_start.json): busier rows.
  ProposalSet set = compute_proposals(*take, nullptr, "velocity", {{"boundary_speed", 1.0}, {"peak_speed", 3.0}});
  REQUIRE(set.rows.size() == 3);
  CHECK(set.rows[2].segments.size() >= 5);
  for (const ProposalRow& r : set.rows) {
    for (const Segment& s : r.segments) {
      CHECK(s.start_frame30 >= 0);
      CHECK(s.end_frame30 < take->frame30_count());
      CHECK(s.end_frame30 > s.start_frame30);
    }
  }
  doc.set_proposals(std::move(set));
  const int id = doc.accept_proposal("velocity", kRowMerged, 0);
  CHECK(doc.clip(id) != nullptr);
}

TEST_CASE("editor document: a take opened with a roles file keeps it in the project") {
  const std::string dir = test::scratch_dir("editor_document_roles");
  const AutosaveDir autosaves(dir + "/autosave");
  // The sample take with every joint renamed: no role can be detected.
  std::string text = file_text(test::source_path("assets/takes/sample.bvh"));
  std::vector<std::string> names;
  for (const char* keyword : {"ROOT ", "JOINT "}) {
    for (std::size_t at = text.find(keyword); at != std::string::npos; at = text.find(keyword, at + 1)) {
      const std::size_t start = at + std::string(keyword).size();
      const std::size_t end = text.find_first_of(" \t\r\n", start);
      names.push_back(text.substr(start, end - start));
    }
  }
  std::string json = "{";
  const std::vector<std::pair<std::string, std::string>> roles = {
      {"sternum", "Spine2"}, {"head", "Head"}, {"pelvis", "Hips"}, {"left_shoulder", "LeftArm"},
      {"left_elbow", "LeftForeArm"}, {"left_wrist", "LeftHand"}, {"right_shoulder", "RightArm"},
      {"right_elbow", "RightForeArm"}, {"right_wrist", "RightHand"}};
  for (const auto& [role, joint] : roles) {
    json += std::string(json.size() > 1 ? ", " : "") + "\"" + role + "\": \"X" + joint + "\"";
  }
  json += "}";
  for (const std::string& name : names) {
    for (const std::string kw : {"ROOT ", "JOINT "}) {
      const std::string from = kw + name + "\n", to = kw + "X" + name + "\n";
      for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + 1)) {
        text.replace(at, from.size(), to);
      }
    }
  }
  const std::string take_path = dir + "/renamed.bvh";
  const std::string roles_path = dir + "/roles.json";
  std::ofstream(take_path) << text;
  std::ofstream(roles_path) << json;

  CHECK_THROWS_WITH_AS(load_take_for_editor(take_path), doctest::Contains("no joint found for role(s) sternum"),
                       InputError);
  LoadOptions options;
  options.roles_path = roles_path;
  EditorDocument doc;
  doc.reset(load_take_for_editor(take_path, options));
  REQUIRE(doc.has_take());
  CHECK(doc.take()->roles.has_required());
  const std::string project = dir + "/p.lsproj";
  doc.save_project(project);
  CHECK(nlohmann::json::parse(file_text(project))["take"]["roles_path"] == fs::absolute(roles_path).string());
  const EditorDocument back = EditorDocument::open_project(project);
  CHECK(back.take()->options.roles_path == fs::absolute(roles_path).string());
  CHECK(back.take()->roles.has_required());
  // A role file that lacks roles is named in the one-line error.
  std::ofstream(dir + "/partial.json") << R"({"head": "XHead"})";
  options.roles_path = dir + "/partial.json";
  CHECK_THROWS_WITH_AS(load_take_for_editor(take_path, options), doctest::Contains("partial.json"), InputError);
}
