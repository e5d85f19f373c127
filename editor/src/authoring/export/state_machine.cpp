#include "labanseg/authoring/export/state_machine.h"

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
    if (state.clip < 0 || state.clip >= clip_count) {
      throw InputError::in_file(source, where + " " + quoted(state.name) + " plays clip " +
                                            std::to_string(state.clip) + ", expected 0.." +
                                            std::to_string(clip_count - 1));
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
    j["states"].push_back({{"name", s.name}, {"clip", s.clip}});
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
    machine.states.push_back({field<std::string>(states[s], "name", where, source),
                              field<int>(states[s], "clip", where, source)});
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
