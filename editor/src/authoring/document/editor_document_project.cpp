// The project file and autosave of an EditorDocument (editor_document.h).
//
//   {"format": "labanseg-project", "version": 1,
//    "take": {"path": "/abs/86_01.amc", "relative": "../data/86_01.amc", "asf_path": "",
//             "animation": "", "roles_path": "" (the --roles file, absolute; "" = detected),
//             "native_fps": 120, "native_frames": 4579},
//    "current_method": "velocity", "method_params": {"velocity": {"min_speed": 0.3}},
//    "proposals": [{"method": "velocity", "params": {...}, "compute_ms": 3.1,
//                   "rows": [{"limb": "right_arm", "segments": [{"start_frame30": 12, ...,
//                             "type": 0, "type_similarity": 0.8 (both absent when untyped)}]}]}],
//    "clips": [{"id": 1, "name": "punch", "start_frame30": 12, "end_frame30": 60, "start_s": 0.4,
//               "end_s": 2.0, "start_native": 48, "end_native": 240, "limb": "both",
//               "method": "velocity", "confidence": 0.5, "effort": null | [12 floats],
//               "type": 0 (-1 = none), "own_name": true}],
//    "types": [{"id": 0, "name": "kick", "order": "sequence" | "random"}], "next_type_id": 1,
//    "rejected": [{"method": ..., "limb": ..., "start_frame30": ..., "end_frame30": ...}],
//    "state_machine": {"entry_clip": 1, "transitions": [{"from": 1, "to": 2,
//                      "condition": "on_end" | "effort" | "event", "value": "", "suggested": true}],
//                      "states_by_type": false},
//    "next_clip_id": 2, "view": {...}   (UI state, stored unread: EditorDocument::view_json)
//    "autosave_of": "/abs/project.lsproj"}        (autosave files only; "" when untitled)
//
// Heatmaps and behaviours are not stored: they are recomputed after opening. The motion-type
// fields ("type", "own_name", "types", "next_type_id", "states_by_type") are optional: projects
// written before them open with no types (and a clip's own name is any but "clip_<id>").
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "labanseg/authoring/document/editor_document.h"
#include "labanseg/authoring/io/atomic_write.h"
#include "labanseg/authoring/io/input_error.h"

namespace labanseg {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "labanseg-project";
constexpr int kVersion = 1;
constexpr std::size_t kMaxProjectBytes = std::size_t(256) << 20;

json params_json(const MethodParams& p) {
  json j = json::object();
  for (const auto& [k, v] : p) j[k] = v;
  return j;
}

json effort_json(bool has, const std::array<float, 12>& e) {
  if (!has) return nullptr;
  json a = json::array();
  for (float v : e) a.push_back(v);
  return a;
}

json segment_json(const Segment& s) {
  json j{{"start_frame30", s.start_frame30}, {"end_frame30", s.end_frame30},
         {"limb", s.limb},                   {"confidence", s.confidence},
         {"effort", effort_json(s.has_effort, s.effort)}};
  if (s.type >= 0) {
    j["type"] = s.type;
    j["type_similarity"] = s.type_similarity;
  }
  return j;
}

// Field access with errors that name the file and the field.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError::in_file(path_, where + ": " + what);
  }
  const json& field(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object()) fail(where, "expected an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(where, std::string("missing field '") + key + "'");
    return *it;
  }
  std::string str(const json& j, const char* key, const std::string& where) const {
    const json& v = field(j, key, where);
    if (!v.is_string()) fail(where + "." + key, "expected a string");
    return v.get<std::string>();
  }
  std::string str_or(const json& j, const char* key, const std::string& fallback) const {
    const auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
  }
  double num(const json& j, const char* key, const std::string& where) const {
    const json& v = field(j, key, where);
    if (!v.is_number()) fail(where + "." + key, "expected a number");
    return v.get<double>();
  }
  int integer(const json& j, const char* key, const std::string& where) const {
    const json& v = field(j, key, where);
    if (!v.is_number_integer()) fail(where + "." + key, "expected an integer");
    const long long x = v.get<long long>();
    if (x < -1000000000LL || x > 1000000000LL) fail(where + "." + key, "integer out of range");
    return static_cast<int>(x);
  }
  // An optional integer: `fallback` when absent, an error when present but not an integer.
  int integer_or(const json& j, const char* key, const std::string& where, int fallback) const {
    return j.contains(key) ? integer(j, key, where) : fallback;
  }
  bool boolean_or(const json& j, const char* key, bool fallback) const {
    const auto it = j.find(key);
    return it != j.end() && it->is_boolean() ? it->get<bool>() : fallback;
  }
  const json& array(const json& j, const char* key, const std::string& where) const {
    const json& v = field(j, key, where);
    if (!v.is_array()) fail(where + "." + key, "expected an array");
    return v;
  }
  MethodParams params(const json& j, const std::string& where) const {
    if (!j.is_object()) fail(where, "expected an object of numbers");
    MethodParams p;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!it->is_number()) fail(where + "." + it.key(), "expected a number");
      p[it.key()] = it->get<double>();
    }
    return p;
  }
  // Reads "effort": null or 12 numbers; returns whether present.
  bool effort(const json& j, const std::string& where, std::array<float, 12>& out) const {
    const auto it = j.find("effort");
    if (it == j.end() || it->is_null()) return false;
    if (!it->is_array() || it->size() != 12) fail(where + ".effort", "expected null or 12 numbers");
    for (std::size_t i = 0; i < 12; ++i) {
      if (!(*it)[i].is_number()) fail(where + ".effort", "expected null or 12 numbers");
      out[i] = (*it)[i].get<float>();
    }
    return true;
  }
  Segment segment(const json& j, const std::string& where) const {
    Segment s;
    s.start_frame30 = integer(j, "start_frame30", where);
    s.end_frame30 = integer(j, "end_frame30", where);
    if (s.end_frame30 < s.start_frame30) fail(where, "end_frame30 before start_frame30");
    s.limb = str_or(j, "limb", kRowMerged);
    s.confidence = num(j, "confidence", where);
    s.has_effort = effort(j, where, s.effort);
    s.type = integer_or(j, "type", where, -1);
    if (s.type >= 0) s.type_similarity = num(j, "type_similarity", where);
    return s;
  }

 private:
  std::string path_;
};

std::string read_text(const std::string& path) {
  return read_file_bytes(path, kMaxProjectBytes);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string absolute_path(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

}  // namespace

std::string autosave_dir() {
  fs::path dir;
  if (const char* d = std::getenv("LABANSEG_AUTOSAVE_DIR"); d != nullptr && *d != '\0') {
    dir = d;
  } else if (const char* x = std::getenv("XDG_STATE_HOME"); x != nullptr && *x != '\0') {
    dir = fs::path(x) / "labanseg";
  } else if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    dir = fs::path(h) / ".local" / "state" / "labanseg";
  } else {
    dir = fs::temp_directory_path() / "labanseg";
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  return dir.string();
}

// [SECTION] Writing

std::string EditorDocument::to_project_json(const std::string& project_path) const {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  json take = json::object();
  if (take_ != nullptr) {
    const std::string abs = absolute_path(take_->path);
    take["path"] = abs;
    std::string relative;
    if (!project_path.empty()) {
      std::error_code ec;
      const fs::path rel =
          fs::path(abs).lexically_relative(fs::path(absolute_path(project_path)).parent_path());
      if (!ec && !rel.empty()) relative = rel.string();
    }
    take["relative"] = relative;
    take["asf_path"] = take_->options.asf_path.empty() ? "" : absolute_path(take_->options.asf_path);
    take["animation"] = take_->options.animation;
    take["roles_path"] =
        take_->options.roles_path.empty() ? "" : absolute_path(take_->options.roles_path);
    take["native_fps"] = take_->native_fps();
    take["native_frames"] = take_->native_frame_count();
  }
  j["take"] = take;
  j["current_method"] = current_method_;
  json mp = json::object();
  for (const auto& [method, p] : params_) mp[method] = params_json(p);
  j["method_params"] = mp;

  json props = json::array();
  for (const auto& [method, set] : proposals_) {
    json rows = json::array();
    for (const ProposalRow& r : set.rows) {
      json segs = json::array();
      for (const Segment& s : r.segments) segs.push_back(segment_json(s));
      rows.push_back(json{{"limb", r.limb}, {"segments", segs}});
    }
    props.push_back(json{{"method", method},
                         {"params", params_json(set.params)},
                         {"compute_ms", set.compute_ms},
                         {"rows", rows}});
  }
  j["proposals"] = props;

  json clips = json::array();
  for (const AcceptedClip& c : edits_.clips) {
    json cj{{"id", c.id},
            {"name", c.name},
            {"start_frame30", c.start_frame30},
            {"end_frame30", c.end_frame30},
            {"limb", c.limb},
            {"method", c.method},
            {"confidence", c.confidence},
            {"effort", effort_json(c.has_effort, c.effort)},
            {"type", c.type},
            {"own_name", c.own_name}};
    if (take_ != nullptr) {
      cj["start_s"] = take_->tracks.time_s(c.start_frame30);
      cj["end_s"] = take_->tracks.time_s(c.end_frame30);
      cj["start_native"] = take_->native_frame(c.start_frame30);
      cj["end_native"] = take_->native_frame(c.end_frame30);
    }
    clips.push_back(cj);
  }
  j["clips"] = clips;
  json rejected = json::array();
  for (const RejectedProposal& r : edits_.rejected) {
    rejected.push_back(json{{"method", r.method},
                            {"limb", r.limb},
                            {"start_frame30", r.start_frame30},
                            {"end_frame30", r.end_frame30}});
  }
  j["rejected"] = rejected;
  json transitions = json::array();
  for (const DocumentTransition& t : edits_.state_machine.transitions) {
    transitions.push_back(json{{"from", t.from_clip},
                               {"to", t.to_clip},
                               {"condition", condition_kind_name(t.condition.kind)},
                               {"value", t.condition.value},
                               {"suggested", t.suggested}});
  }
  j["state_machine"] = json{{"entry_clip", edits_.state_machine.entry_clip},
                            {"transitions", transitions},
                            {"states_by_type", edits_.state_machine.states_by_type}};
  json types = json::array();
  for (const auto& [id, t] : edits_.types) {
    types.push_back(json{{"id", id}, {"name", t.name}, {"order", variation_order_name(t.order)}});
  }
  j["types"] = types;
  j["next_clip_id"] = edits_.next_clip_id;
  j["next_type_id"] = edits_.next_type_id;
  json view = json::object();
  if (!view_json_.empty()) {
    view = json::parse(view_json_, nullptr, false);
    if (!view.is_object()) view = json::object();
  }
  j["view"] = view;
  return j.dump(1);
}

void EditorDocument::save_project(const std::string& path) {
  const std::string old_autosave = autosave_path();
  write_file_atomically(path, to_project_json(path));
  project_path_ = absolute_path(path);
  saved_revision_ = revision_;
  autosaved_revision_ = revision_;
  recovered_ = false;
  std::error_code ec;
  fs::remove(old_autosave, ec);
  discard_autosave();
}

void EditorDocument::set_project_path(const std::string& path) {
  project_path_ = path.empty() ? "" : absolute_path(path);
}

// [SECTION] Reading

EditorDocument EditorDocument::from_project_json(const std::string& text, const std::string& path,
                                                 bool recovering) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError::at_byte(path, e.byte > 0 ? e.byte - 1 : 0, "not valid JSON");
  }
  const Reader r(path);
  if (!j.is_object()) r.fail("top level", "expected an object");
  if (r.str(j, "format", "top level") != kFormat) {
    r.fail("format", std::string("expected \"") + kFormat + "\"");
  }
  const int version = r.integer(j, "version", "top level");
  if (version != kVersion) {
    r.fail("version", "this editor reads version " + std::to_string(kVersion) + ", the file is version " +
                          std::to_string(version));
  }
  std::string recorded_project;
  if (recovering) recorded_project = r.str_or(j, "autosave_of", "");
  const std::string base_project = recovering ? recorded_project : absolute_path(path);

  // The take: absolute path first, then relative to the project's folder.
  const json& tj = r.field(j, "take", "top level");
  const std::string abs = r.str(tj, "path", "take");
  const std::string rel = r.str_or(tj, "relative", "");
  std::string take_path = abs;
  std::error_code ec;
  if (!fs::exists(abs, ec) && !rel.empty() && !base_project.empty()) {
    const fs::path candidate = fs::path(base_project).parent_path() / rel;
    if (fs::exists(candidate, ec)) take_path = candidate.lexically_normal().string();
  }
  LoadOptions options;
  options.asf_path = r.str_or(tj, "asf_path", "");
  options.animation = r.str_or(tj, "animation", "");
  options.roles_path = r.str_or(tj, "roles_path", "");  // absent in projects before --roles
  std::shared_ptr<const LoadedTake> take;
  try {
    take = load_take_for_editor(take_path, options);
  } catch (const InputError& e) {
    throw InputError::in_file(path, std::string("cannot open the project's take: ") + e.what());
  }

  EditorDocument doc;
  doc.take_ = take;
  doc.current_method_ = r.str(j, "current_method", "top level");
  const json& mp = r.field(j, "method_params", "top level");
  if (!mp.is_object()) r.fail("method_params", "expected an object");
  for (auto it = mp.begin(); it != mp.end(); ++it) {
    doc.params_[it.key()] = r.params(*it, "method_params." + it.key());
  }
  const json& props = r.array(j, "proposals", "top level");
  for (std::size_t i = 0; i < props.size(); ++i) {
    const std::string where = "proposals[" + std::to_string(i) + "]";
    ProposalSet set;
    set.method = r.str(props[i], "method", where);
    set.params = r.params(r.field(props[i], "params", where), where + ".params");
    set.compute_ms = r.num(props[i], "compute_ms", where);
    const json& rows = r.array(props[i], "rows", where);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const std::string rw = where + ".rows[" + std::to_string(k) + "]";
      ProposalRow row;
      row.limb = r.str(rows[k], "limb", rw);
      const json& segs = r.array(rows[k], "segments", rw);
      for (std::size_t s = 0; s < segs.size(); ++s) {
        row.segments.push_back(r.segment(segs[s], rw + ".segments[" + std::to_string(s) + "]"));
      }
      set.rows.push_back(std::move(row));
    }
    doc.proposals_[set.method] = std::move(set);
  }
  const json& clips = r.array(j, "clips", "top level");
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const std::string where = "clips[" + std::to_string(i) + "]";
    AcceptedClip c;
    c.id = r.integer(clips[i], "id", where);
    c.name = r.str(clips[i], "name", where);
    c.start_frame30 = r.integer(clips[i], "start_frame30", where);
    c.end_frame30 = r.integer(clips[i], "end_frame30", where);
    if (c.id <= 0) r.fail(where + ".id", "expected a positive id");
    if (c.end_frame30 <= c.start_frame30 || c.start_frame30 < 0 ||
        c.end_frame30 >= take->frame30_count()) {
      r.fail(where, "bounds " + std::to_string(c.start_frame30) + "-" + std::to_string(c.end_frame30) +
                        " are not inside the take's " + std::to_string(take->frame30_count()) +
                        " frames at 30 Hz");
    }
    if (doc.clip_index(c.id) >= 0) r.fail(where + ".id", "duplicate id " + std::to_string(c.id));
    c.limb = r.str_or(clips[i], "limb", kRowMerged);
    c.method = r.str_or(clips[i], "method", "manual");
    c.confidence = r.num(clips[i], "confidence", where);
    c.has_effort = r.effort(clips[i], where, c.effort);
    c.type = r.integer_or(clips[i], "type", where, -1);
    c.own_name = r.boolean_or(clips[i], "own_name", c.name != "clip_" + std::to_string(c.id));
    doc.edits_.clips.push_back(c);
  }
  doc.sort_clips();
  const json& rejected = r.array(j, "rejected", "top level");
  for (std::size_t i = 0; i < rejected.size(); ++i) {
    const std::string where = "rejected[" + std::to_string(i) + "]";
    doc.edits_.rejected.push_back(RejectedProposal{r.str(rejected[i], "method", where),
                                                   r.str(rejected[i], "limb", where),
                                                   r.integer(rejected[i], "start_frame30", where),
                                                   r.integer(rejected[i], "end_frame30", where)});
  }
  const json& sm = r.field(j, "state_machine", "top level");
  doc.edits_.state_machine.entry_clip = r.integer(sm, "entry_clip", "state_machine");
  const json& transitions = r.array(sm, "transitions", "state_machine");
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const std::string where = "state_machine.transitions[" + std::to_string(i) + "]";
    DocumentTransition t;
    t.from_clip = r.integer(transitions[i], "from", where);
    t.to_clip = r.integer(transitions[i], "to", where);
    if (doc.clip_index(t.from_clip) < 0 || doc.clip_index(t.to_clip) < 0) {
      r.fail(where, "refers to a clip id that is not in clips");
    }
    const std::string kind = r.str(transitions[i], "condition", where);
    if (!condition_kind_from_name(kind, t.condition.kind)) {
      r.fail(where + ".condition", "expected on_end, effort or event, got '" + kind + "'");
    }
    t.condition.value = r.str_or(transitions[i], "value", "");
    t.suggested = r.boolean_or(transitions[i], "suggested", false);
    doc.edits_.state_machine.transitions.push_back(t);
  }
  doc.edits_.state_machine.states_by_type = r.boolean_or(sm, "states_by_type", false);
  if (j.contains("types")) {
    const json& types = r.array(j, "types", "top level");
    for (std::size_t i = 0; i < types.size(); ++i) {
      const std::string where = "types[" + std::to_string(i) + "]";
      DocumentType t;
      const int id = r.integer(types[i], "id", where);
      t.name = r.str(types[i], "name", where);
      const std::string order = r.str(types[i], "order", where);
      if (!variation_order_from_name(order, t.order)) {
        r.fail(where + ".order", "expected sequence or random, got '" + order + "'");
      }
      doc.edits_.types[id] = t;
    }
  }
  doc.edits_.next_clip_id = r.integer(j, "next_clip_id", "top level");
  doc.edits_.next_type_id = r.integer_or(j, "next_type_id", "top level", 0);
  for (const AcceptedClip& c : doc.edits_.clips) {
    if (c.id >= doc.edits_.next_clip_id) doc.edits_.next_clip_id = c.id + 1;
    if (c.type >= doc.edits_.next_type_id) doc.edits_.next_type_id = c.type + 1;
  }
  if (const auto v = j.find("view"); v != j.end() && v->is_object()) doc.view_json_ = v->dump();
  doc.project_path_ = recovering ? recorded_project : absolute_path(path);
  doc.recovered_ = recovering;
  if (recovering) {
    doc.revision_ = 1;  // dirty until saved
    doc.autosaved_revision_ = 1;
  }
  return doc;
}

EditorDocument EditorDocument::open_project(const std::string& path) {
  return from_project_json(read_text(path), path, false);
}

// [SECTION] Autosave and recovery

namespace {
std::string untitled_autosave(const std::string& take_path) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a(absolute_path(take_path))));
  return (fs::path(autosave_dir()) / ("untitled-" + std::string(hex) + ".lsproj.autosave")).string();
}
std::string project_autosave(const std::string& project_path) {
  return absolute_path(project_path) + ".autosave";
}
}  // namespace

std::string EditorDocument::autosave_path() const {
  if (!project_path_.empty()) return project_autosave(project_path_);
  if (take_ != nullptr) return untitled_autosave(take_->path);
  return "";
}

bool EditorDocument::autosave() {
  if (take_ == nullptr || autosaved_revision_ == revision_ || !is_dirty()) return false;
  json j = json::parse(to_project_json(project_path_));
  j["autosave_of"] = project_path_;
  write_file_atomically(autosave_path(), j.dump(1));
  autosaved_revision_ = revision_;
  return true;
}

void EditorDocument::discard_autosave() const {
  const std::string p = autosave_path();
  if (p.empty()) return;
  std::error_code ec;
  fs::remove(p, ec);
}

std::string EditorDocument::find_recovery(const std::string& project_path,
                                          const std::string& take_path) {
  std::error_code ec;
  if (!project_path.empty()) {
    const std::string a = project_autosave(project_path);
    if (!fs::exists(a, ec)) return "";
    if (fs::exists(project_path, ec) &&
        fs::last_write_time(a, ec) < fs::last_write_time(project_path, ec)) {
      return "";
    }
    return a;
  }
  if (take_path.empty()) return "";
  const std::string a = untitled_autosave(take_path);
  return fs::exists(a, ec) ? a : "";
}

EditorDocument EditorDocument::recover(const std::string& autosave_file) {
  return from_project_json(read_text(autosave_file), autosave_file, true);
}

}  // namespace labanseg
