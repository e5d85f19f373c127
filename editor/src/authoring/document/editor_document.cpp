// EditorDocument: the take, method parameters, proposals, edits and undo/redo
// (editor_document.h). Project files and autosave: editor_document_project.cpp; proposals:
// editor_document_proposals.cpp; motion types: editor_document_types.cpp.
#include "labanseg/authoring/document/editor_document.h"

#include <algorithm>
#include <cmath>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_roles.h"
#include "labanseg/authoring/segmentation/behaviours.h"
#include "trimmed.h"

namespace labanseg {

// [SECTION] Take

int LoadedTake::native_frame(int frame30) const {
  if (tracks.frame_count() == 0) return 0;
  const int f = std::clamp(frame30, 0, tracks.frame_count() - 1);
  return std::clamp(tracks.native_frame(f), 0, std::max(0, take.frame_count - 1));
}

int LoadedTake::frame30_at(double seconds) const {
  const int n = tracks.frame_count();
  if (n == 0 || !std::isfinite(seconds)) return 0;
  return std::clamp(static_cast<int>(std::lround(seconds * tracks.fps)), 0, n - 1);
}

std::shared_ptr<const LoadedTake> load_take_for_editor(const std::string& path,
                                                       const LoadOptions& options) {
  auto t = std::make_shared<LoadedTake>();
  t->path = path;
  t->options = options;
  t->take = load_take(path, options);
  t->roles = take_roles(t->take, options.roles_path);
  require_roles(t->take, t->roles, options.roles_path);
  t->tracks = make_body_tracks(t->take, t->roles);
  t->world = forward_kinematics(t->take);
  t->behaviours = find_behaviours(t->tracks);  // once per take: the editor's behaviours row
  return t;
}

// [SECTION] Conditions

bool condition_kind_from_name(const std::string& name, ConditionKind& out) {
  for (ConditionKind k : {ConditionKind::kOnEnd, ConditionKind::kEffort, ConditionKind::kEvent}) {
    if (name == condition_kind_name(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

// [SECTION] Document: take and parameters

void EditorDocument::reset(std::shared_ptr<const LoadedTake> take, const std::string& method) {
  *this = EditorDocument();
  take_ = std::move(take);
  current_method_ = method;
}

void EditorDocument::set_current_method(const std::string& method) {
  if (method == current_method_) return;
  current_method_ = method;
  ++params_generation_;
  touch();
}

const MethodParams& EditorDocument::method_params(const std::string& method) const {
  static const MethodParams kEmpty;
  const auto it = params_.find(method);
  return it == params_.end() ? kEmpty : it->second;
}

void EditorDocument::set_method_param(const std::string& method, const std::string& name,
                                      double value) {
  MethodParams& p = params_[method];
  const auto it = p.find(name);
  if (it != p.end() && it->second == value) return;
  p[name] = value;
  ++params_generation_;
  touch();
}

// [SECTION] Document: proposals

const ProposalRow* ProposalSet::row(const std::string& limb) const {
  for (const ProposalRow& r : rows) {
    if (r.limb == limb) return &r;
  }
  return nullptr;
}

bool EditorDocument::set_proposals(ProposalSet set) {
  const auto it = proposals_.find(set.method);
  if (it != proposals_.end() && it->second.generation > set.generation) return false;
  const std::string method = set.method;
  proposals_[method] = std::move(set);  // recomputable: not an edit, does not dirty
  return true;
}

const ProposalSet* EditorDocument::proposals(const std::string& method) const {
  const auto it = proposals_.find(method);
  return it == proposals_.end() ? nullptr : &it->second;
}

const Segment* EditorDocument::find_proposal(const std::string& method, const std::string& limb,
                                             int index) const {
  const ProposalSet* set = proposals(method);
  if (set == nullptr) return nullptr;
  const ProposalRow* row = set->row(limb);
  if (row == nullptr || index < 0 || index >= static_cast<int>(row->segments.size())) return nullptr;
  return &row->segments[static_cast<std::size_t>(index)];
}

bool EditorDocument::is_rejected(const std::string& method, const std::string& limb,
                                 const Segment& s) const {
  const RejectedProposal key{method, limb, s.start_frame30, s.end_frame30};
  return std::find(edits_.rejected.begin(), edits_.rejected.end(), key) != edits_.rejected.end();
}

// [SECTION] Document: edits

void EditorDocument::begin_edit(const char* label) {
  undo_.push_back(Step{label, edits_});
  if (undo_.size() > kMaxUndoSteps) undo_.erase(undo_.begin());
  redo_.clear();
  touch();
}

void EditorDocument::sort_clips() {
  std::stable_sort(edits_.clips.begin(), edits_.clips.end(),
                   [](const AcceptedClip& a, const AcceptedClip& b) {
                     if (a.start_frame30 != b.start_frame30) return a.start_frame30 < b.start_frame30;
                     return a.id < b.id;
                   });
}

std::string EditorDocument::unique_clip_name(const std::string& base, int except_id) const {
  auto used = [&](const std::string& n) {
    for (const AcceptedClip& c : edits_.clips) {
      if (c.id != except_id && c.name == n) return true;
    }
    return false;
  };
  if (!used(base)) return base;
  for (int k = 2;; ++k) {
    const std::string candidate = base + "_" + std::to_string(k);
    if (!used(candidate)) return candidate;
  }
}

int EditorDocument::accept_proposal(const std::string& method, const std::string& limb,
                                    int index) {
  const Segment* s = find_proposal(method, limb, index);
  if (s == nullptr) return 0;
  const Segment seg = *s;
  int type = accepted_type_of(method, seg);
  begin_edit("Accept clip");
  if (type < 0 && seg.type >= 0) type = claim_type_id(seg.type);
  return add_accepted(method, limb, seg, type);
}

int EditorDocument::add_accepted(const std::string& method, const std::string& limb, const Segment& seg,
                                 int type) {
  AcceptedClip c;
  c.id = edits_.next_clip_id++;
  c.name = unique_clip_name("clip_" + std::to_string(c.id), c.id);
  c.start_frame30 = seg.start_frame30;
  c.end_frame30 = seg.end_frame30;
  c.limb = limb;
  c.method = method;
  c.confidence = seg.confidence;
  c.has_effort = seg.has_effort;
  c.effort = seg.effort;
  c.type = type;
  const RejectedProposal key{method, limb, seg.start_frame30, seg.end_frame30};
  edits_.rejected.erase(std::remove(edits_.rejected.begin(), edits_.rejected.end(), key),
                        edits_.rejected.end());
  edits_.clips.push_back(c);
  sort_clips();
  return c.id;
}

int EditorDocument::add_clip(int start_frame30, int end_frame30, const std::string& name) {
  if (take_ == nullptr || take_->frame30_count() < 2) return 0;
  const int last = take_->frame30_count() - 1;
  int a = std::clamp(std::min(start_frame30, end_frame30), 0, last - 1);
  int b = std::clamp(std::max(start_frame30, end_frame30), a + 1, last);
  begin_edit("Add clip");
  AcceptedClip c;
  c.id = edits_.next_clip_id++;
  c.name = unique_clip_name(name.empty() ? "clip_" + std::to_string(c.id) : name, c.id);
  c.start_frame30 = a;
  c.end_frame30 = b;
  c.limb = kRowMerged;
  c.method = "manual";
  edits_.clips.push_back(c);
  sort_clips();
  return c.id;
}

bool EditorDocument::reject_proposal(const std::string& method, const std::string& limb, int index) {
  const Segment* s = find_proposal(method, limb, index);
  if (s == nullptr || is_rejected(method, limb, *s)) return false;
  const RejectedProposal key{method, limb, s->start_frame30, s->end_frame30};
  begin_edit("Reject proposal");
  edits_.rejected.push_back(key);
  return true;
}

bool EditorDocument::unreject_proposal(const std::string& method, const std::string& limb,
                                       int index) {
  const Segment* s = find_proposal(method, limb, index);
  if (s == nullptr || !is_rejected(method, limb, *s)) return false;
  const RejectedProposal key{method, limb, s->start_frame30, s->end_frame30};
  begin_edit("Restore proposal");
  edits_.rejected.erase(std::remove(edits_.rejected.begin(), edits_.rejected.end(), key),
                        edits_.rejected.end());
  return true;
}

bool EditorDocument::rename_clip(int id, const std::string& name) {
  const int i = clip_index(id);
  const std::string n = trimmed(name);
  if (i < 0 || n.empty() || edits_.clips[static_cast<std::size_t>(i)].name == n) return false;
  if (unique_clip_name(n, id) != n) return false;
  begin_edit("Rename clip");
  edits_.clips[static_cast<std::size_t>(i)].name = n;
  edits_.clips[static_cast<std::size_t>(i)].own_name = true;
  return true;
}

bool EditorDocument::set_clip_bounds(int id, int start_frame30, int end_frame30) {
  const int i = clip_index(id);
  if (i < 0 || take_ == nullptr) return false;
  const int last = take_->frame30_count() - 1;
  const int a = std::clamp(start_frame30, 0, std::max(0, last));
  const int b = std::clamp(end_frame30, 0, std::max(0, last));
  if (b < a + 1) return false;
  AcceptedClip& c = edits_.clips[static_cast<std::size_t>(i)];
  if (c.start_frame30 == a && c.end_frame30 == b) return false;
  begin_edit("Adjust clip");
  AcceptedClip& clip = edits_.clips[static_cast<std::size_t>(clip_index(id))];
  clip.start_frame30 = a;
  clip.end_frame30 = b;
  sort_clips();
  return true;
}

bool EditorDocument::remove_clip(int id) {
  const int i = clip_index(id);
  if (i < 0) return false;
  begin_edit("Delete clip");
  edits_.clips.erase(edits_.clips.begin() + i);
  auto& tr = edits_.state_machine.transitions;
  tr.erase(std::remove_if(tr.begin(), tr.end(),
                          [id](const DocumentTransition& t) { return t.from_clip == id || t.to_clip == id; }),
           tr.end());
  if (edits_.state_machine.entry_clip == id) edits_.state_machine.entry_clip = 0;
  return true;
}

bool EditorDocument::add_transition(const DocumentTransition& t) {
  if (clip_index(t.from_clip) < 0 || clip_index(t.to_clip) < 0) return false;
  begin_edit("Add transition");
  edits_.state_machine.transitions.push_back(t);
  return true;
}

bool EditorDocument::remove_transition(int index) {
  auto& tr = edits_.state_machine.transitions;
  if (index < 0 || index >= static_cast<int>(tr.size())) return false;
  begin_edit("Remove transition");
  tr.erase(tr.begin() + index);
  return true;
}

bool EditorDocument::set_transition(int index, const DocumentTransition& t) {
  auto& tr = edits_.state_machine.transitions;
  if (index < 0 || index >= static_cast<int>(tr.size())) return false;
  if (clip_index(t.from_clip) < 0 || clip_index(t.to_clip) < 0) return false;
  if (tr[static_cast<std::size_t>(index)] == t) return false;
  begin_edit("Edit transition");
  edits_.state_machine.transitions[static_cast<std::size_t>(index)] = t;
  return true;
}

bool EditorDocument::set_entry_clip(int id) {
  if (id != 0 && clip_index(id) < 0) return false;
  if (edits_.state_machine.entry_clip == id) return false;
  begin_edit("Set entry state");
  edits_.state_machine.entry_clip = id;
  return true;
}

int EditorDocument::suggest_transitions() {
  // Consecutive pairs in take order.
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i + 1 < edits_.clips.size(); ++i) {
    pairs.emplace_back(edits_.clips[i].id, edits_.clips[i + 1].id);
  }
  auto consecutive = [&](const DocumentTransition& t) {
    return std::find(pairs.begin(), pairs.end(), std::make_pair(t.from_clip, t.to_clip)) != pairs.end();
  };
  // Keep hand-made transitions and suggestions that still follow the take order, in order.
  std::vector<DocumentTransition> next;
  for (const DocumentTransition& t : edits_.state_machine.transitions) {
    if (!t.suggested || consecutive(t)) next.push_back(t);
  }
  int added = 0;
  for (const auto& [from, to] : pairs) {
    const bool exists = std::any_of(next.begin(), next.end(), [&, f = from, t2 = to](const DocumentTransition& o) {
      return o.from_clip == f && o.to_clip == t2;
    });
    if (exists) continue;
    DocumentTransition t;
    t.from_clip = from;
    t.to_clip = to;
    t.condition = TransitionCondition{ConditionKind::kOnEnd, ""};
    t.suggested = true;
    next.push_back(t);
    ++added;
  }
  if (next == edits_.state_machine.transitions) return 0;
  begin_edit("Suggest transitions");
  edits_.state_machine.transitions = std::move(next);
  return added;
}

StateMachine EditorDocument::state_machine() const {
  // Per clip first (state i plays clip i), grouped by type afterwards when asked.
  StateMachine m;
  for (std::size_t i = 0; i < edits_.clips.size(); ++i) {
    m.states.push_back(StateMachineState{edits_.clips[i].name, static_cast<int>(i)});
  }
  for (const DocumentTransition& t : edits_.state_machine.transitions) {
    const int from = clip_index(t.from_clip), to = clip_index(t.to_clip);
    if (from >= 0 && to >= 0) m.transitions.push_back(StateMachineTransition{from, to, t.condition});
  }
  const int entry = clip_index(edits_.state_machine.entry_clip);
  m.initial = entry >= 0 ? entry : 0;
  if (!edits_.state_machine.states_by_type) return m;
  std::vector<int> types;
  std::map<int, std::string> names;
  std::map<int, VariationOrder> orders;
  for (const AcceptedClip& c : edits_.clips) types.push_back(c.type);
  for (const auto& [id, t] : edits_.types) {
    if (!t.name.empty()) names[id] = t.name;
    orders[id] = t.order;
  }
  return group_states_by_type(m, types, names, orders);
}

const AcceptedClip* EditorDocument::clip(int id) const {
  const int i = clip_index(id);
  return i < 0 ? nullptr : &edits_.clips[static_cast<std::size_t>(i)];
}

int EditorDocument::clip_index(int id) const {
  for (std::size_t i = 0; i < edits_.clips.size(); ++i) {
    if (edits_.clips[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

// [SECTION] Document: undo / redo

std::string EditorDocument::undo_label() const { return undo_.empty() ? "" : undo_.back().label; }
std::string EditorDocument::redo_label() const { return redo_.empty() ? "" : redo_.back().label; }

bool EditorDocument::undo() {
  if (undo_.empty()) return false;
  Step step = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back(Step{step.label, edits_});
  edits_ = std::move(step.edits);
  touch();
  return true;
}

bool EditorDocument::redo() {
  if (redo_.empty()) return false;
  Step step = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back(Step{step.label, edits_});
  edits_ = std::move(step.edits);
  touch();
  return true;
}

}  // namespace labanseg
