// The state machine model: the default machine from clip order, JSON round trip, and every
// validation and parse error as a one-line message naming the state or transition.
#include "labanseg/authoring/export/state_machine.h"

#include <doctest/doctest.h>

#include <functional>

#include "labanseg/authoring/io/input_error.h"
#include "expect_input_error.h"

using namespace labanseg;
using labanseg::test::expect_input_error;

namespace {

bool same(const StateMachine& a, const StateMachine& b) {
  if (a.initial != b.initial || a.states.size() != b.states.size() ||
      a.transitions.size() != b.transitions.size()) {
    return false;
  }
  for (std::size_t s = 0; s < a.states.size(); ++s) {
    if (a.states[s].name != b.states[s].name || a.states[s].clip != b.states[s].clip) return false;
  }
  for (std::size_t t = 0; t < a.transitions.size(); ++t) {
    const auto& x = a.transitions[t];
    const auto& y = b.transitions[t];
    if (x.from != y.from || x.to != y.to || x.condition.kind != y.condition.kind ||
        x.condition.value != y.condition.value) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("the default state machine chains the clips in take order") {
  const StateMachine m = default_state_machine({"reach_01", "punch_02", "wave_03"});
  REQUIRE(m.states.size() == 3);
  CHECK(m.states[1].name == "punch_02");
  CHECK(m.states[2].clip == 2);
  CHECK(m.initial == 0);
  REQUIRE(m.transitions.size() == 2);
  CHECK(m.transitions[0].from == 0);
  CHECK(m.transitions[0].to == 1);
  CHECK(m.transitions[1].from == 1);
  CHECK(m.transitions[1].to == 2);
  CHECK(m.transitions[1].condition.kind == ConditionKind::kOnEnd);
  CHECK(m.find("wave_03") == 2);
  CHECK(m.find("nope") == -1);
  validate_state_machine(m, 3, "default");
  CHECK(default_state_machine({}).states.empty());
  CHECK(default_state_machine({"only"}).transitions.empty());
}

TEST_CASE("state machine JSON round trip keeps every field") {
  StateMachine m = default_state_machine({"idle", "punch", "wave"});
  m.initial = 2;
  m.transitions.push_back({0, 1, {ConditionKind::kEffort, "sudden"}});
  m.transitions.push_back({2, 0, {ConditionKind::kEvent, "greet back"}});
  const std::string json = state_machine_to_json(m);
  CHECK(json.find("\"format\": \"labanseg-state-machine\"") != std::string::npos);
  CHECK(json.find("\"from\": \"idle\"") != std::string::npos);
  const StateMachine back = state_machine_from_json(json, "m.json");
  CHECK(same(m, back));
  validate_state_machine(back, 3, "m.json");
  CHECK(state_machine_to_json(back) == json);
}

TEST_CASE("effort condition values are the eight non-neutral elements") {
  for (const char* v :
       {"indirect", "direct", "sustained", "sudden", "light", "strong", "free", "bound"}) {
    CHECK(is_effort_condition_value(v));
  }
  CHECK(!is_effort_condition_value("neutral"));
  CHECK(!is_effort_condition_value("Sudden"));
  CHECK(!is_effort_condition_value(""));
}

TEST_CASE("state machine validation names what is wrong") {
  const StateMachine good = default_state_machine({"a", "b"});
  expect_input_error([] { validate_state_machine(StateMachine{}, 0, "sm.json"); },
                     "sm.json: the state machine has no state");
  StateMachine m = good;
  m.states[1].name = "";
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); }, "state 2 has an empty name");
  m = good;
  m.states[1].name = "a";
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); },
                     "state 2: the name 'a' is used by another state");
  m = good;
  m.states[1].clip = 2;
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); },
                     "state 2 'b' plays clip 2, expected 0..1");
  m = good;
  m.initial = 5;
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); }, "initial state index 5");
  m = good;
  m.transitions[0].to = 9;
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); },
                     "transition 1 ('a' -> #9) names a state that does not exist");
  m = good;
  m.transitions[0].condition.value = "x";
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); },
                     "an on_end condition takes no value");
  m = good;
  m.transitions[0].condition = {ConditionKind::kEffort, "quick"};
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); },
                     "transition 1 ('a' -> 'b'): effort condition 'quick' is not one of");
  m = good;
  m.transitions[0].condition = {ConditionKind::kEvent, ""};
  expect_input_error([&] { validate_state_machine(m, 2, "sm.json"); }, "the event has no name");
}

TEST_CASE("state machine JSON errors are one line naming the field") {
  const std::string head = R"({"format": "labanseg-state-machine", "version": 1, )";
  const std::string states = R"("states": [{"name": "a", "clip": 0}, {"name": "b", "clip": 1}], )";
  const auto parse = [](const std::string& text) { state_machine_from_json(text, "sm.json"); };
  expect_input_error([&] { parse("[1, 2"); }, "sm.json: not a JSON object");
  expect_input_error([&] { parse(R"({"format": "x"})"); }, "not a state machine");
  expect_input_error([&] { parse(R"({"format": "labanseg-state-machine", "version": 2})"); },
                     "state machine version 2 (this build reads version 1)");
  expect_input_error([&] { parse(head + R"("states": [], "initial": "a"})"); },
                     "file: missing field 'transitions'");
  expect_input_error(
      [&] {
        parse(head + R"("states": [{"name": 3, "clip": 0}], "transitions": [], "initial": "a"})");
      },
      "state 1: field 'name' has the wrong type");
  expect_input_error([&] { parse(head + states + R"("transitions": [], "initial": "c"})"); },
                     "initial: no state is called 'c'");
  expect_input_error(
      [&] {
        parse(
            head + states +
            R"("transitions": [{"from": "a", "to": "z", "condition": {"kind": "on_end"}}], "initial": "a"})");
      },
      "transition 1: no state is called 'z'");
  expect_input_error(
      [&] {
        parse(
            head + states +
            R"("transitions": [{"from": "a", "to": "b", "condition": {"kind": "timer"}}], "initial": "a"})");
      },
      "transition 1: unknown condition kind 'timer' (expected on_end, effort or event)");
  expect_input_error(
      [&] {
        parse(head + states + R"("transitions": [{"from": "a", "to": "b"}], "initial": "a"})");
      },
      "transition 1: missing field 'condition'");
}

TEST_CASE("one state per motion type: variations in take order, transitions mapped onto the states") {
  // Clips in take order: kick, punch, kick, idle (untyped), kick, punch.
  const std::vector<std::string> names = {"kick", "punch_a", "kick_2", "idle", "kick_3", "punch_b"};
  const std::vector<int> types = {4, 7, 4, -1, 4, 7};
  StateMachine per_clip = default_state_machine(names);  // 0->1->2->3->4->5 on end
  per_clip.transitions.push_back({5, 0, {ConditionKind::kEvent, "again"}});
  per_clip.transitions.push_back({5, 2, {ConditionKind::kEvent, "again"}});  // the same once grouped
  per_clip.initial = 2;
  const StateMachine m = group_states_by_type(per_clip, types, {{4, "kick"}}, {{4, VariationOrder::kRandom}});
  REQUIRE(m.states.size() == 3);
  // Where each type's first clip was; the type's name, else type_<id>; untyped clips keep theirs.
  CHECK(m.states[0].name == "kick");
  CHECK(m.states[0].type == 4);
  CHECK(m.states[0].variations == std::vector<int>{0, 2, 4});
  CHECK(m.states[0].clip == 0);
  CHECK(m.states[0].order == VariationOrder::kRandom);
  CHECK(m.states[1].name == "type_7");
  CHECK(m.states[1].variations == std::vector<int>{1, 5});
  CHECK(m.states[1].order == VariationOrder::kSequence);
  CHECK(m.states[2].name == "idle");
  CHECK(m.states[2].type == -1);
  CHECK(m.states[2].clips() == std::vector<int>{3});
  // On end: kick->punch, punch->kick, kick->idle, idle->kick (then kick->punch again: dropped);
  // the two "again" events are equal once grouped: one kept.
  REQUIRE(m.transitions.size() == 5);
  CHECK(m.transitions[0].from == 0);
  CHECK(m.transitions[0].to == 1);
  CHECK(m.transitions[1].from == 1);
  CHECK(m.transitions[1].to == 0);
  CHECK(m.transitions[2].from == 0);
  CHECK(m.transitions[2].to == 2);
  CHECK(m.transitions[3].from == 2);
  CHECK(m.transitions[3].to == 0);
  CHECK(m.transitions[4].condition.kind == ConditionKind::kEvent);
  CHECK(m.initial == 0);  // clip 2 is a kick
  CHECK_NOTHROW(validate_state_machine(m, 6, "grouped"));

  // Round trip: variations, type and order come back.
  const StateMachine back = state_machine_from_json(state_machine_to_json(m), "grouped.json");
  CHECK(same(back, m));
  for (std::size_t s = 0; s < m.states.size(); ++s) {
    CHECK(back.states[s].variations == m.states[s].variations);
    CHECK(back.states[s].type == m.states[s].type);
    CHECK(back.states[s].order == m.states[s].order);
  }

  // A type named like a clip of its own is made unique; a type of one clip is a plain state.
  const StateMachine named = group_states_by_type(default_state_machine({"kick", "wave"}), {-1, 1}, {{1, "kick"}});
  CHECK(named.states[0].name == "kick");
  CHECK(named.states[1].name == "kick_2");
  CHECK(named.states[1].type == 1);
  CHECK(named.states[1].variations.empty());
}

TEST_CASE("state machines written before motion types still read; bad variations are refused") {
  // A version 1 file without "variations", "type" or "order": each state plays its clip.
  const StateMachine old = state_machine_from_json(
      R"({"format": "labanseg-state-machine", "version": 1, "initial": "a",
          "states": [{"name": "a", "clip": 0}, {"name": "b", "clip": 1}], "transitions": []})",
      "old.json");
  REQUIRE(old.states.size() == 2);
  CHECK(old.states[1].clips() == std::vector<int>{1});
  CHECK(old.states[1].type == -1);
  CHECK(old.states[1].order == VariationOrder::kSequence);

  expect_input_error(
      [] {
        state_machine_from_json(
            R"({"format": "labanseg-state-machine", "version": 1, "initial": "a",
                "states": [{"name": "a", "clip": 0, "variations": [0, 1], "order": "shuffle"}],
                "transitions": []})",
            "o.json");
      },
      "o.json: state 1: unknown order 'shuffle' (expected sequence or random)");
  StateMachine m = default_state_machine({"a", "b"});
  m.states[0].variations = {0, 5};
  expect_input_error([&] { validate_state_machine(m, 2, "v.json"); }, "v.json: state 1 'a' plays clip 5, expected 0..1");
  m.states[0].variations = {1, 0};
  expect_input_error([&] { validate_state_machine(m, 2, "v.json"); }, "v.json: state 1 'a': its clip 0 is not its first variation");
}
