// The animation state machine an animator wires from accepted clips (DESIGN.md, editor:
// "wire accepted clips into an animation state machine, and export it all as glTF clips").
//
// A state plays one clip (an animation of the exported .glb, by index), or one of several: the
// variations of a motion type (motion_types.h: eight kicks are one kick state with eight
// variations), picked in order or at random each time the state is entered; a transition leaves
// its `from` state for its `to` state when its condition holds:
//   - on_end: the from state's clip has played to its end;
//   - effort: the game reports a motion with this Effort element ("sudden", "strong", ...;
//     the runtime's segment events carry them), e.g. a Sudden player motion -> "punch";
//   - event:  the game raises the named event (any non-empty name, e.g. "jump").
// This is a plain document model: the editor edits it, the glTF writer stores it in the
// scene's extras, samples/state_machine_player walks it. JSON form: docs/export.md.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace labanseg {

enum class ConditionKind { kOnEnd, kEffort, kEvent };
// "on_end", "effort", "event".
const char* condition_kind_name(ConditionKind kind);

struct TransitionCondition {
  ConditionKind kind = ConditionKind::kOnEnd;
  // kOnEnd: empty. kEffort: a non-neutral element name as effort_element_name gives it
  // ("indirect", "direct", "sustained", "sudden", "light", "strong", "free", "bound").
  // kEvent: the event's name.
  std::string value;
};

// How a state with several variations picks the one it plays when it is entered.
enum class VariationOrder { kSequence, kRandom };
// "sequence", "random".
const char* variation_order_name(VariationOrder order);
// Parses variation_order_name(); false for anything else.
bool variation_order_from_name(std::string_view name, VariationOrder& out);

struct StateMachineState {
  StateMachineState() = default;
  // A state that plays one clip.
  StateMachineState(std::string state_name, int clip_index) : name(std::move(state_name)), clip(clip_index) {}

  std::string name;  // unique, non-empty; by default the clip's name
  int clip = 0;      // index of the clip (glTF animation) this state plays, 0-based; with
                     // variations, the first of them (what a reader of one clip per state plays)
  int type = -1;     // the motion type its clips are instances of; -1 = not grouped
  // Clip indices of the state's variations in take order; empty = `clip` alone.
  std::vector<int> variations;
  VariationOrder order = VariationOrder::kSequence;  // sequence: the next in take order, wrapping

  // The clips the state may play: `variations`, or `clip` alone when there are none.
  std::vector<int> clips() const { return variations.empty() ? std::vector<int>{clip} : variations; }
};

struct StateMachineTransition {
  int from = 0;  // state indices, 0-based
  int to = 0;
  TransitionCondition condition;
};

struct StateMachine {
  std::vector<StateMachineState> states;
  // Checked in order: when several fire at once, the first listed wins.
  std::vector<StateMachineTransition> transitions;
  int initial = 0;  // index of the state playing first

  // Index of the state called `name`, or -1.
  int find(std::string_view name) const;
};

// One state per clip, named after it and in the given order (the take's order), each clip
// going on to the next when it ends; the last clip has no transition; the first is initial.
// An empty list gives an empty machine.
StateMachine default_state_machine(const std::vector<std::string>& clip_names);

// One state per motion type (`clip_types[i]` is clip i's type, -1 = none; from
// Segment::type): the states of `per_clip` (state i plays clip i, as default_state_machine and
// the editor make it) whose clips share a type become one state, placed where the type's first
// clip was, named `type_names[type]` when given (else "type_<type>"; made unique with a
// "_<k>" suffix), its clips the variations in take order, picked in `orders[type]` (default
// sequence). Untyped clips keep their own state. Transitions are mapped onto the merged
// states; one that now leaves and enters the same state (kick_1 -> kick_2) or repeats an
// earlier one (same states and condition) is dropped. The initial state is the one holding
// the initial clip.
StateMachine group_states_by_type(const StateMachine& per_clip, const std::vector<int>& clip_types,
                                  const std::map<int, std::string>& type_names = {},
                                  const std::map<int, VariationOrder>& orders = {});

// True for the eight element names an kEffort condition accepts.
bool is_effort_condition_value(std::string_view value);

// Throws InputError "SOURCE: message" naming the state or transition when: there is no
// state, a name is empty or repeated, a clip index (or a variation's) is outside
// [0, clip_count), a state with variations does not list its `clip` first, a transition
// or `initial` names a state that does not exist, an on_end condition has a value, an effort
// condition's value is not an element name, or an event's name is empty.
void validate_state_machine(const StateMachine& machine, int clip_count, const std::string& source);

// JSON text (docs/export.md, "State machine"): states and transitions refer to states by
// name; every state has "variations" (clip indices) and "order", a typed one "type". Does not
// validate.
std::string state_machine_to_json(const StateMachine& machine);
// Parses that text; `source` names it in errors. Throws InputError "SOURCE: message" for
// malformed JSON, a missing or mistyped field, an unknown condition kind or a transition
// naming a state that does not exist, or an unknown order. A state without "variations" (files
// written before motion types) plays its "clip" alone. Call validate_state_machine for the rest.
StateMachine state_machine_from_json(std::string_view text, const std::string& source);

}  // namespace labanseg
