// Motion types in the editor's document (editor_document.h): which document type a proposal
// joins when accepted, "accept all of this type", naming a type and the order its state plays
// its variations in, one state per type, and the clips as the export writes them.
#include <algorithm>

#include "labanseg/authoring/document/editor_document.h"
#include "trimmed.h"

namespace labanseg {

namespace {

// Spans (30 Hz frames, inclusive) that share more than one boundary frame: the export refuses
// such clips (validate_export_clips), so "accept all" does not make them.
bool overlaps(int a0, int a1, int b0, int b1) { return a0 < b1 && b0 < a1; }

}  // namespace

int EditorDocument::accepted_type_of(const std::string& method, const Segment& s) const {
  const ProposalSet* set = proposals(method);
  if (s.type < 0 || set == nullptr) return -1;
  for (const ProposalRow& row : set->rows) {
    for (const Segment& other : row.segments) {
      if (other.type != s.type) continue;
      for (const AcceptedClip& c : edits_.clips) {
        if (c.type >= 0 && c.method == method && c.limb == row.limb && c.start_frame30 == other.start_frame30 &&
            c.end_frame30 == other.end_frame30) {
          return c.type;
        }
      }
    }
  }
  return -1;
}

int EditorDocument::claim_type_id(int proposal_type) {
  const bool free = proposal_type >= 0 && type_clip_count(proposal_type) == 0 && type(proposal_type) == nullptr;
  const int id = free ? proposal_type : edits_.next_type_id;
  edits_.next_type_id = std::max(edits_.next_type_id, id + 1);
  return id;
}

std::vector<int> EditorDocument::proposals_of_type(const std::string& method, const std::string& limb,
                                                   int index) const {
  const Segment* picked = find_proposal(method, limb, index);
  if (picked == nullptr || picked->type < 0) return {};
  const std::vector<Segment>& row = proposals(method)->row(limb)->segments;
  std::vector<std::pair<int, int>> taken;  // spans of clips and of proposals already chosen
  for (const AcceptedClip& c : edits_.clips) taken.emplace_back(c.start_frame30, c.end_frame30);
  std::vector<int> out;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const Segment& s = row[i];
    if (s.type != picked->type || is_rejected(method, limb, s)) continue;
    const bool clash = std::any_of(taken.begin(), taken.end(), [&](const std::pair<int, int>& t) {
      return overlaps(s.start_frame30, s.end_frame30, t.first, t.second);
    });
    if (clash) continue;
    taken.emplace_back(s.start_frame30, s.end_frame30);
    out.push_back(static_cast<int>(i));
  }
  return out;
}

int EditorDocument::accept_all_of_type(const std::string& method, const std::string& limb, int index) {
  const std::vector<int> chosen = proposals_of_type(method, limb, index);
  if (chosen.empty()) return 0;
  int type = accepted_type_of(method, *find_proposal(method, limb, index));
  begin_edit("Accept all of type");
  if (type < 0) type = claim_type_id(find_proposal(method, limb, index)->type);
  for (int i : chosen) add_accepted(method, limb, *find_proposal(method, limb, i), type);
  return static_cast<int>(chosen.size());
}

bool EditorDocument::name_type(int type, const std::string& name) {
  const std::string n = trimmed(name);
  if (n.empty() || type_clip_count(type) == 0) return false;
  // The names its clips take (in take order, so the first unnamed one gets the name itself),
  // worked out in place and put back when nothing would change.
  const std::vector<AcceptedClip> before = edits_.clips;
  for (AcceptedClip& c : edits_.clips) {
    if (c.type == type && !c.own_name) c.name = unique_clip_name(n, c.id);
  }
  const std::vector<AcceptedClip> after = edits_.clips;
  edits_.clips = before;
  const DocumentType* current = this->type(type);
  bool changed = current == nullptr || current->name != n;
  for (std::size_t i = 0; i < after.size(); ++i) changed |= after[i].name != before[i].name;
  if (!changed) return false;
  begin_edit("Name type");
  edits_.clips = after;
  edits_.types[type].name = n;
  return true;
}

bool EditorDocument::set_type_order(int type, VariationOrder order) {
  if (type_clip_count(type) == 0) return false;
  const DocumentType* current = this->type(type);
  if ((current ? current->order : VariationOrder::kSequence) == order) return false;
  begin_edit("Set variation order");
  edits_.types[type].order = order;
  return true;
}

bool EditorDocument::set_states_by_type(bool by_type) {
  if (edits_.state_machine.states_by_type == by_type) return false;
  begin_edit(by_type ? "One state per type" : "One state per clip");
  edits_.state_machine.states_by_type = by_type;
  return true;
}

std::string EditorDocument::type_name(int type) const {
  const DocumentType* t = this->type(type);
  return t != nullptr && !t->name.empty() ? t->name : "type_" + std::to_string(type);
}

const DocumentType* EditorDocument::type(int type) const {
  const auto it = edits_.types.find(type);
  return it == edits_.types.end() ? nullptr : &it->second;
}

int EditorDocument::type_clip_count(int type) const {
  if (type < 0) return 0;
  return static_cast<int>(std::count_if(edits_.clips.begin(), edits_.clips.end(),
                                        [type](const AcceptedClip& c) { return c.type == type; }));
}

std::vector<ExportClip> EditorDocument::export_clips() const {
  std::vector<ExportClip> clips;
  if (take_ == nullptr) return clips;
  for (const AcceptedClip& c : edits_.clips) {
    ExportClip e;
    e.name = c.name;
    e.start_frame = take_->native_frame(c.start_frame30) + 1;
    e.end_frame = take_->native_frame(c.end_frame30) + 1;
    e.segment_id = c.id;
    e.limb = c.limb;
    e.confidence = c.confidence;
    e.has_effort = c.has_effort;
    e.effort = c.effort;
    e.type = c.type;
    clips.push_back(e);
  }
  assign_variations(clips);
  return clips;
}

}  // namespace labanseg
