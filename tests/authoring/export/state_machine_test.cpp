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
