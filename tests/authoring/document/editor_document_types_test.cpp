// Motion types and behaviours in the editor's document (editor_document.h): typed proposal
// rows, the take's behaviours, "accept all of this type", naming a type, one state per type
// with its variations, the export's type and variation, and the project file keeping them.
// Proposals here are made by hand (known types) on the project's synthetic sample take.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include <doctest/doctest.h>

#include "labanseg/authoring/document/editor_document.h"
#include "editor_take_fixture.h"
#include "test_data.h"

using namespace labanseg;
namespace fs = std::filesystem;

namespace {

Segment typed(int start30, int end30, int type) {
  Segment s;
  s.start_frame30 = start30;
  s.end_frame30 = end30;
  s.limb = "";
  s.confidence = 0.5;
  s.type = type;
  s.type_similarity = type >= 0 ? 0.8 : 0.0;
  return s;
}

// A document on the sample take whose "velocity" merged row holds, in take order:
//   0: [0, 40] type 0      1: [50, 90] type 1     2: [100, 140] type 0
//   3: [130, 170] type 0 (overlaps 2)             4: [200, 240] type 0 (rejected below)
//   5: [300, 340] type 1   6: [400, 440] untyped  7: [500, 540] type 0
EditorDocument typed_document() {
  EditorDocument doc;
  doc.reset(test::sample_editor_take());
  ProposalSet set;
  set.method = "velocity";
  set.rows.push_back(ProposalRow{kRowMerged,
                                 {typed(0, 40, 0), typed(50, 90, 1), typed(100, 140, 0), typed(130, 170, 0),
                                  typed(200, 240, 0), typed(300, 340, 1), typed(400, 440, -1), typed(500, 540, 0)}});
  REQUIRE(doc.set_proposals(std::move(set)));
  REQUIRE(doc.reject_proposal("velocity", kRowMerged, 4));
  return doc;
}

std::vector<int> starts(const EditorDocument& doc) {
  std::vector<int> out;
  for (const AcceptedClip& c : doc.clips()) out.push_back(c.start_frame30);
  return out;
}

}  // namespace

TEST_CASE("editor document types: every proposal row is typed; the take's behaviours tile it") {
  EditorDocument doc;
  doc.reset(test::sample_editor_take());
  const ProposalSet set = compute_proposals(*doc.take(), nullptr, "velocity", {});
  for (const ProposalRow& row : set.rows) {
    REQUIRE_FALSE(row.segments.empty());
    for (const Segment& s : row.segments) {
      CHECK(s.type >= 0);
      CHECK(s.type_similarity >= 0.0);
      CHECK(s.type_similarity <= 1.0);
    }
  }
  // The rows are typed together: a span proposed by an arm's row and by the merged row has one
  // type (one colour on the timeline).
  int shared = 0;
  for (const Segment& arm : set.row(kRowRightArm)->segments) {
    for (const Segment& both : set.row(kRowMerged)->segments) {
      if (arm.start_frame30 != both.start_frame30 || arm.end_frame30 != both.end_frame30) continue;
      CHECK(arm.type == both.type);
      ++shared;
    }
  }
  CHECK(shared > 0);
  // Computed once with the take: consecutive, from the first frame to the last.
  const BehaviourSegmentation* b = doc.behaviours();
  REQUIRE(b != nullptr);
  REQUIRE_FALSE(b->behaviours.empty());
  CHECK(b->behaviours.front().start_frame30 == 0);
  CHECK(b->behaviours.back().end_frame30 == doc.take()->frame30_count() - 1);
  for (std::size_t i = 1; i < b->behaviours.size(); ++i) {
    CHECK(b->behaviours[i].start_frame30 == b->behaviours[i - 1].end_frame30 + 1);
    CHECK(b->behaviours[i].type < b->types);
  }
  CHECK(&doc.take()->behaviours == b);
}

TEST_CASE("editor document types: accept all of this type, one undo step") {
  EditorDocument doc = typed_document();
  // Type 0, not rejected, not overlapping what is taken: 0, 2 and 7 (3 overlaps 2, 4 is rejected).
  CHECK(doc.proposals_of_type("velocity", kRowMerged, 2) == std::vector<int>{0, 2, 7});
  CHECK(doc.proposals_of_type("velocity", kRowMerged, 6).empty());  // untyped
  CHECK(doc.accept_all_of_type("velocity", kRowMerged, 6) == 0);
  CHECK(doc.undo_label() == "Reject proposal");

  REQUIRE(doc.accept_all_of_type("velocity", kRowMerged, 2) == 3);
  CHECK(doc.undo_label() == "Accept all of type");
  CHECK(starts(doc) == std::vector<int>{0, 100, 500});
  const int kick = doc.clips()[0].type;
  CHECK(kick == 0);  // the proposals' type number while it is free: a clip keeps its colour
  for (const AcceptedClip& c : doc.clips()) CHECK(c.type == kick);
  CHECK(doc.type_clip_count(kick) == 3);
  // Nothing is left to take: a second time does nothing.
  CHECK(doc.proposals_of_type("velocity", kRowMerged, 0).empty());
  CHECK(doc.accept_all_of_type("velocity", kRowMerged, 0) == 0);

  // Accepting one proposal joins the type of the clips its row type already gave; another row
  // type makes a new document type; an untyped proposal gives an untyped clip.
  const int overlap = doc.accept_proposal("velocity", kRowMerged, 3);
  const int other = doc.accept_proposal("velocity", kRowMerged, 1);
  const int plain = doc.accept_proposal("velocity", kRowMerged, 6);
  CHECK(doc.clip(overlap)->type == kick);
  CHECK(doc.clip(other)->type == 1);
  CHECK(doc.clip(plain)->type == -1);

  // Undo takes the whole group back at once; redo brings it again.
  for (int k = 0; k < 3; ++k) REQUIRE(doc.undo());
  CHECK(doc.clips().size() == 3);
  REQUIRE(doc.undo());
  CHECK(doc.clips().empty());
  REQUIRE(doc.redo());
  CHECK(starts(doc) == std::vector<int>{0, 100, 500});
}

TEST_CASE("editor document types: naming a type names its clips without a name of their own") {
  EditorDocument doc = typed_document();
  REQUIRE(doc.accept_all_of_type("velocity", kRowMerged, 0) == 3);
  const int kick = doc.clips()[0].type;
  const int second = doc.clips()[1].id;
  CHECK(doc.type_name(kick) == "type_" + std::to_string(kick));
  CHECK_FALSE(doc.clips()[1].own_name);

  // The animator renames the second kick, then names the type after it.
  REQUIRE(doc.rename_clip(second, "kick"));
  CHECK(doc.clip(second)->own_name);
  REQUIRE(doc.name_type(kick, "  kick "));
  CHECK(doc.undo_label() == "Name type");
  CHECK(doc.type_name(kick) == "kick");
  CHECK(doc.clip(second)->name == "kick");  // its own name stays
  CHECK(doc.clips()[0].name == "kick_2");   // the others take the type's, unique, in take order
  CHECK(doc.clips()[2].name == "kick_3");
  CHECK_FALSE(doc.clips()[0].own_name);
  CHECK_FALSE(doc.name_type(kick, "kick"));  // nothing changes
  CHECK_FALSE(doc.name_type(kick, " "));
  CHECK_FALSE(doc.name_type(99, "wave"));  // no clip has it

  // Naming it again renames the clips it named, not the animator's.
  REQUIRE(doc.name_type(kick, "front kick"));
  CHECK(doc.clips()[0].name == "front kick");
  CHECK(doc.clips()[2].name == "front kick_2");
  CHECK(doc.clip(second)->name == "kick");

  REQUIRE(doc.undo());
  REQUIRE(doc.undo());
  CHECK(doc.clips()[0].name == "clip_1");
  CHECK(doc.type(kick) == nullptr);
}

TEST_CASE("editor document types: one state per type, its clips the variations, in the order chosen") {
  EditorDocument doc = typed_document();
  REQUIRE(doc.accept_all_of_type("velocity", kRowMerged, 0) == 3);  // [0], [100], [500]
  const int wave = doc.clip(doc.accept_proposal("velocity", kRowMerged, 1))->type;  // [50]
  const int plain = doc.accept_proposal("velocity", kRowMerged, 6);                  // [400]
  const int kick = doc.clips()[0].type;
  CHECK(doc.suggest_transitions() == 4);  // 0 -> 50 -> 100 -> 400 -> 500
  REQUIRE(doc.name_type(kick, "kick"));

  // Per clip until the animator asks for one state per type.
  CHECK(doc.state_machine().states.size() == 5);
  REQUIRE(doc.set_states_by_type(true));
  CHECK(doc.undo_label() == "One state per type");
  CHECK_FALSE(doc.set_states_by_type(true));
  REQUIRE(doc.set_type_order(kick, VariationOrder::kRandom));
  CHECK_FALSE(doc.set_type_order(kick, VariationOrder::kRandom));
  CHECK_FALSE(doc.set_type_order(99, VariationOrder::kRandom));

  const StateMachine m = doc.state_machine();
  REQUIRE(m.states.size() == 3);
  CHECK(m.states[0].name == "kick");
  CHECK(m.states[0].variations == std::vector<int>{0, 2, 4});  // clip indices in take order
  CHECK(m.states[0].order == VariationOrder::kRandom);
  CHECK(m.states[1].name == "type_" + std::to_string(wave));
  CHECK(m.states[1].clips() == std::vector<int>{1});
  CHECK(m.states[2].name == doc.clip(plain)->name);
  CHECK(m.initial == 0);
  // kick -> wave -> kick -> plain -> kick, on end: four distinct transitions.
  CHECK(m.transitions.size() == 4);
  const std::vector<ExportClip> clips = doc.export_clips();
  CHECK_NOTHROW(validate_state_machine(m, static_cast<int>(clips.size()), "doc"));

  // The export's clips: type and variation (0-based within the type, in take order).
  REQUIRE(clips.size() == 5);
  CHECK(clips[0].variation == 0);
  CHECK(clips[2].variation == 1);
  CHECK(clips[4].variation == 2);
  CHECK(clips[1].type == wave);
  CHECK(clips[1].variation == 0);
  CHECK(clips[3].type == -1);
  CHECK(clips[3].variation == -1);
  CHECK(clips[0].start_frame == doc.take()->native_frame(0) + 1);
}

TEST_CASE("editor document types: the project keeps types, names, orders and proposals' types") {
  const std::string dir = test::scratch_dir("editor_document_types");
  setenv("LABANSEG_AUTOSAVE_DIR", (dir + "/autosave").c_str(), 1);
  EditorDocument doc = typed_document();
  REQUIRE(doc.accept_all_of_type("velocity", kRowMerged, 0) == 3);
  const int kick = doc.clips()[0].type;
  REQUIRE(doc.rename_clip(doc.clips()[1].id, "kick"));
  REQUIRE(doc.name_type(kick, "kick"));
  REQUIRE(doc.set_type_order(kick, VariationOrder::kRandom));
  REQUIRE(doc.set_states_by_type(true));
  const std::string project = dir + "/types.lsproj";
  doc.save_project(project);

  EditorDocument back = EditorDocument::open_project(project);
  REQUIRE(back.clips().size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(back.clips()[i].type == kick);
    CHECK(back.clips()[i].name == doc.clips()[i].name);
    CHECK(back.clips()[i].own_name == doc.clips()[i].own_name);
  }
  REQUIRE(back.type(kick) != nullptr);
  CHECK(back.type(kick)->name == "kick");
  CHECK(back.type(kick)->order == VariationOrder::kRandom);
  CHECK(back.edits().state_machine.states_by_type);
  CHECK(back.edits().next_type_id == doc.edits().next_type_id);
  const std::vector<Segment>& row = back.proposals("velocity")->row(kRowMerged)->segments;
  CHECK(row[1].type == 1);
  CHECK(row[1].type_similarity == doctest::Approx(0.8));
  CHECK(row[6].type == -1);
  CHECK(back.state_machine().states.size() == 1);

  // A project written before motion types: no type anywhere; a renamed clip has its own name.
  nlohmann::json j = nlohmann::json::parse(doc.to_project_json(project));
  j.erase("types");
  j.erase("next_type_id");
  j["state_machine"].erase("states_by_type");
  for (auto& c : j["clips"]) {
    c.erase("type");
    c.erase("own_name");
  }
  for (auto& r : j["proposals"][0]["rows"]) {
    for (auto& s : r["segments"]) {
      s.erase("type");
      s.erase("type_similarity");
    }
  }
  const std::string old = dir + "/old.lsproj";
  std::ofstream(old) << j.dump(1);
  EditorDocument legacy = EditorDocument::open_project(old);
  REQUIRE(legacy.clips().size() == 3);
  CHECK(legacy.clips()[0].type == -1);
  CHECK(legacy.clips()[1].own_name);  // "kick"
  CHECK_FALSE(legacy.edits().state_machine.states_by_type);
  CHECK(legacy.proposals("velocity")->row(kRowMerged)->segments[0].type == -1);
  CHECK(legacy.state_machine().states.size() == 3);
  unsetenv("LABANSEG_AUTOSAVE_DIR");
}
