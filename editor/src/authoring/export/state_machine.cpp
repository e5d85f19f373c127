#include "labanseg/authoring/export/state_machine.h"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

namespace {
constexpr const char* kFormat = "labanseg-state-machine";
constexpr int kVersion = 1;
constexpr std::size_t kMaxStates = 100000;
constexpr std::size_t kMaxTransitions = 1000000;

std::string quoted(const std::string& name) {
  return "'" + name + "'";
}

std::string describe(const StateMachine& machine, std::size_t t) {
  const StateMachineTransition& tr = machine.transitions[t];
  const auto name = [&](int s) {
    return s >= 0 && s < static_cast<int>(machine.states.size())
               ? quoted(machine.states[static_cast<std::size_t>(s)].name)
               : "#" + std::to_string(s);
  };
  return "transition " + std::to_string(t + 1) + " (" + name(tr.from) + " -> " + name(tr.to) + ")";
}

template <typename T>
T field(const nlohmann::json& object, const char* name, const std::string& where,
        const std::string& source) {
  const auto it = object.find(name);
  if (it == object.end()) {
    throw InputError::in_file(source, where + ": missing field '" + name + "'");
  }
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError::in_file(source, where + ": field '" + name + "' has the wrong type");
  }
}

}  // namespace

const char* condition_kind_name(ConditionKind kind) {
  switch (kind) {
    case ConditionKind::kOnEnd:
      return "on_end";
    case ConditionKind::kEffort:
      return "effort";
    case ConditionKind::kEvent:
      return "event";
  }
  return "unknown";
}

const char* variation_order_name(VariationOrder order) {
  return order == VariationOrder::kRandom ? "random" : "sequence";
}

bool variation_order_from_name(std::string_view name, VariationOrder& out) {
  for (VariationOrder o : {VariationOrder::kSequence, VariationOrder::kRandom}) {
    if (name == variation_order_name(o)) {
      out = o;
      return true;
    }
  }
  return false;
}

int StateMachine::find(std::string_view name) const {
  for (std::size_t s = 0; s < states.size(); ++s) {
    if (states[s].name == name) return static_cast<int>(s);
  }
  return -1;
}

StateMachine default_state_machine(const std::vector<std::string>& clip_names) {
  StateMachine machine;
  for (std::size_t c = 0; c < clip_names.size(); ++c) {
    machine.states.push_back({clip_names[c], static_cast<int>(c)});
    if (c + 1 < clip_names.size()) {
      machine.transitions.push_back(
          {static_cast<int>(c), static_cast<int>(c + 1), {ConditionKind::kOnEnd, ""}});
    }
  }
  return machine;
}

StateMachine group_states_by_type(const StateMachine& per_clip, const std::vector<int>& clip_types,
                                  const std::map<int, std::string>& type_names,
                                  const std::map<int, VariationOrder>& orders) {
  const auto type_of = [&](const StateMachineState& s) {
    return s.clip >= 0 && s.clip < static_cast<int>(clip_types.size())
               ? clip_types[static_cast<std::size_t>(s.clip)]
               : -1;
  };
  StateMachine out;
  std::vector<int> merged(per_clip.states.size());  // per_clip state -> out state
  std::map<int, int> state_of_type;
  for (std::size_t s = 0; s < per_clip.states.size(); ++s) {
    const StateMachineState& state = per_clip.states[s];
    const int type = type_of(state);
    const auto known = state_of_type.find(type);
    if (type >= 0 && known != state_of_type.end()) {
      out.states[static_cast<std::size_t>(known->second)].variations.push_back(state.clip);
      merged[s] = known->second;
      continue;
    }
    StateMachineState grouped = state;
    if (type >= 0) {
      const auto named = type_names.find(type);
      grouped.name = named != type_names.end() ? named->second : "type_" + std::to_string(type);
      grouped.type = type;
      grouped.variations = {state.clip};
      const auto order = orders.find(type);
      grouped.order = order != orders.end() ? order->second : VariationOrder::kSequence;
      state_of_type[type] = static_cast<int>(out.states.size());
    }
    merged[s] = static_cast<int>(out.states.size());
    out.states.push_back(grouped);
  }
  // Unique names: a type's name may be a clip's (the clip the animator named first). A type
  // of one clip is a plain one-clip state (as state_machine_from_json reads it back).
  std::set<std::string> used;
  for (StateMachineState& state : out.states) {
    if (state.variations.size() == 1) state.variations.clear();
    const std::string base = state.name;
    for (int k = 2; !used.insert(state.name).second; ++k) state.name = base + "_" + std::to_string(k);
  }
  const auto state_at = [&](int s) {
    return s >= 0 && s < static_cast<int>(merged.size()) ? merged[static_cast<std::size_t>(s)] : s;
  };
  for (const StateMachineTransition& t : per_clip.transitions) {
    StateMachineTransition mapped{state_at(t.from), state_at(t.to), t.condition};
    if (mapped.from == mapped.to) continue;
    const bool repeated =
        std::any_of(out.transitions.begin(), out.transitions.end(), [&](const StateMachineTransition& o) {
          return o.from == mapped.from && o.to == mapped.to && o.condition.kind == mapped.condition.kind &&
                 o.condition.value == mapped.condition.value;
        });
    if (!repeated) out.transitions.push_back(mapped);
  }
  out.initial = state_at(per_clip.initial);
  return out;
}

bool is_effort_condition_value(std::string_view value) {
  for (int f = 0; f < kEffortFactorCount; ++f) {
    for (int e : {0, 2}) {
      if (value == effort_element_name(static_cast<EffortFactor>(f), e)) return true;
    }
  }
  return false;
}

void validate_state_machine(const StateMachine& machine, int clip_count,
                            const std::string& source) {
  if (machine.states.empty()) throw InputError::in_file(source, "the state machine has no state");
  std::set<std::string> names;
  for (std::size_t s = 0; s < machine.states.size(); ++s) {
    const StateMachineState& state = machine.states[s];
    const std::string where = "state " + std::to_string(s + 1);
    if (state.name.empty()) throw InputError::in_file(source, where + " has an empty name");
    if (!names.insert(state.name).second) {
      throw InputError::in_file(
          source, where + ": the name " + quoted(state.name) + " is used by another state");
    }
    for (int clip : state.clips()) {
      if (clip < 0 || clip >= clip_count) {
        throw InputError::in_file(source, where + " " + quoted(state.name) + " plays clip " +
                                              std::to_string(clip) + ", expected 0.." +
                                              std::to_string(clip_count - 1));
      }
    }
    if (!state.variations.empty() && state.variations.front() != state.clip) {
      throw InputError::in_file(source, where + " " + quoted(state.name) + ": its clip " +
                                            std::to_string(state.clip) +
                                            " is not its first variation");
    }
  }
  const int n = static_cast<int>(machine.states.size());
  if (machine.initial < 0 || machine.initial >= n) {
    throw InputError::in_file(
        source, "the initial state index " + std::to_string(machine.initial) + " is not a state");
  }
  for (std::size_t t = 0; t < machine.transitions.size(); ++t) {
    const StateMachineTransition& tr = machine.transitions[t];
    const std::string where = describe(machine, t);
    if (tr.from < 0 || tr.from >= n || tr.to < 0 || tr.to >= n) {
      throw InputError::in_file(source, where + " names a state that does not exist");
    }
    const std::string& value = tr.condition.value;
    switch (tr.condition.kind) {
      case ConditionKind::kOnEnd:
        if (!value.empty()) {
          throw InputError::in_file(source, where + ": an on_end condition takes no value");
        }
        break;
      case ConditionKind::kEffort:
        if (!is_effort_condition_value(value)) {
          throw InputError::in_file(
              source, where + ": effort condition " + quoted(value) +
                          " is not one of indirect, direct, sustained, sudden, light, strong, "
                          "free, bound");
        }
        break;
      case ConditionKind::kEvent:
        if (value.empty()) throw InputError::in_file(source, where + ": the event has no name");
        break;
    }
  }
}

std::string state_machine_to_json(const StateMachine& machine) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  const auto name = [&](int s) {
    return s >= 0 && s < static_cast<int>(machine.states.size())
               ? machine.states[static_cast<std::size_t>(s)].name
               : std::string();
  };
  j["initial"] = name(machine.initial);
  j["states"] = nlohmann::json::array();
  for (const StateMachineState& s : machine.states) {
    nlohmann::json state = {{"name", s.name}, {"clip", s.clip}};
    if (s.type >= 0) state["type"] = s.type;
    state["variations"] = s.clips();
    state["order"] = variation_order_name(s.order);
    j["states"].push_back(state);
  }
  j["transitions"] = nlohmann::json::array();
  for (const StateMachineTransition& t : machine.transitions) {
    nlohmann::json condition = {{"kind", condition_kind_name(t.condition.kind)}};
    if (t.condition.kind != ConditionKind::kOnEnd) condition["value"] = t.condition.value;
    j["transitions"].push_back(
        {{"from", name(t.from)}, {"to", name(t.to)}, {"condition", condition}});
  }
  return j.dump(2) + "\n";
}

StateMachine state_machine_from_json(std::string_view text, const std::string& source) {
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError::in_file(source, "not a JSON object");
  if (j.value("format", std::string()) != kFormat) {
    throw InputError::in_file(
        source, std::string("not a state machine (expected \"format\": \"") + kFormat + "\")");
  }
  const int version = field<int>(j, "version", "file", source);
  if (version != kVersion) {
    throw InputError::in_file(source, "state machine version " + std::to_string(version) +
                                          " (this build reads version " + std::to_string(kVersion) +
                                          ")");
  }
  const auto states = field<nlohmann::json>(j, "states", "file", source);
  const auto transitions = field<nlohmann::json>(j, "transitions", "file", source);
  if (!states.is_array() || !transitions.is_array()) {
    throw InputError::in_file(source, "'states' and 'transitions' must be arrays");
  }
  if (states.size() > kMaxStates || transitions.size() > kMaxTransitions) {
    throw InputError::in_file(source, "more than " + std::to_string(kMaxStates) + " states or " +
                                          std::to_string(kMaxTransitions) + " transitions");
  }
  StateMachine machine;
  for (std::size_t s = 0; s < states.size(); ++s) {
    const std::string where = "state " + std::to_string(s + 1);
    if (!states[s].is_object()) throw InputError::in_file(source, where + ": not an object");
    StateMachineState state;
    state.name = field<std::string>(states[s], "name", where, source);
    state.clip = field<int>(states[s], "clip", where, source);
    // Optional (motion types); absent in files written before them.
    if (states[s].contains("type")) state.type = field<int>(states[s], "type", where, source);
    if (states[s].contains("variations")) {
      state.variations = field<std::vector<int>>(states[s], "variations", where, source);
    }
    if (states[s].contains("order")) {
      const std::string order = field<std::string>(states[s], "order", where, source);
      if (!variation_order_from_name(order, state.order)) {
        throw InputError::in_file(source, where + ": unknown order " + quoted(order) +
                                              " (expected sequence or random)");
      }
    }
    // One variation is the plain one-clip state: keep the list empty, as made in code.
    if (state.variations.size() == 1 && state.variations.front() == state.clip) state.variations.clear();
    machine.states.push_back(state);
  }
  const auto state_index = [&](const std::string& name, const std::string& where) {
    const int s = machine.find(name);
    if (s < 0) throw InputError::in_file(source, where + ": no state is called " + quoted(name));
    return s;
  };
  machine.initial = state_index(field<std::string>(j, "initial", "file", source), "initial");
  for (std::size_t t = 0; t < transitions.size(); ++t) {
    const std::string where = "transition " + std::to_string(t + 1);
    const nlohmann::json& jt = transitions[t];
    if (!jt.is_object()) throw InputError::in_file(source, where + ": not an object");
    StateMachineTransition tr;
    tr.from = state_index(field<std::string>(jt, "from", where, source), where);
    tr.to = state_index(field<std::string>(jt, "to", where, source), where);
    const auto condition = field<nlohmann::json>(jt, "condition", where, source);
    if (!condition.is_object()) {
      throw InputError::in_file(source, where + ": 'condition' must be an object");
    }
    const std::string kind = field<std::string>(condition, "kind", where + " condition", source);
    if (kind == "on_end") {
      tr.condition.kind = ConditionKind::kOnEnd;
    } else if (kind == "effort") {
      tr.condition.kind = ConditionKind::kEffort;
    } else if (kind == "event") {
      tr.condition.kind = ConditionKind::kEvent;
    } else {
      throw InputError::in_file(source, where + ": unknown condition kind " + quoted(kind) +
                                            " (expected on_end, effort or event)");
    }
    if (condition.contains("value")) {
      tr.condition.value = field<std::string>(condition, "value", where + " condition", source);
    }
    machine.transitions.push_back(tr);
  }
  return machine;
}

}  // namespace labanseg
