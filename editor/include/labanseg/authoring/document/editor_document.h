// The editor's document (DESIGN.md "Tracy: the document lives apart from the panels"): the
// open take, the proposals of each segmentation method per limb, the clips the animator
// accepted (named, with adjusted bounds), the animation state machine wired from them, and
// undo/redo over every edit. Project files (JSON, atomic) and autosave/recovery live here too.
// Motion types (motion_types.h) group proposals and clips ("these eight clips are the same
// kick"); behaviours (behaviours.h) are the take's stretches of one activity.
// No ImGui, no GL: the labanseg-editor panels only draw this model and call its edit methods.
//
// [SECTION] Take            LoadedTake (with its behaviours), load_take_for_editor
// [SECTION] Proposals       ProposalRow, LimbHeatmap, ProposalSet, compute_proposals
// [SECTION] Edits           AcceptedClip, RejectedProposal, DocumentType, DocumentStateMachine,
//                           DocumentEdits
// [SECTION] Document        EditorDocument (edits with undo/redo, project save/load, autosave)
//
// Frames: every segment and clip bound in the document is in 30 Hz classifier frames
// (BodyTracks frames, inclusive); LoadedTake::native_frame() converts for display and export.
//
// Threading: an EditorDocument is used from one thread (the UI's). compute_proposals() reads
// only a LoadedTake and an EffortModel, both immutable and shared by pointer, so it runs on a
// worker thread while the UI keeps editing; its result is applied with set_proposals().
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "labanseg/authoring/export/gltf_writer.h"
#include "labanseg/authoring/export/state_machine.h"
#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/authoring/io/take.h"
#include "labanseg/authoring/io/take_loader.h"
#include "labanseg/authoring/segmentation/behaviours.h"
#include "labanseg/authoring/segmentation/segmentation.h"
#include "labanseg/runtime/effort_model.h"
#include "labanseg/runtime/joint_roles.h"
#include "labanseg/runtime/limb.h"
#include "labanseg/runtime/segment_band.h"

namespace labanseg {

// [SECTION] Take ---------------------------------------------------------------------------

// A take as the editor holds it: the source, its roles, 30 Hz body tracks (what the methods
// read) and world positions of every joint at the native rate (what the viewport draws).
// Immutable once built; shared between the document and segmentation jobs.
struct LoadedTake {
  std::string path;     // as given (absolute when opened through the editor)
  LoadOptions options;  // how it was read (ASF beside an AMC, glTF animation)
  Take take;
  RoleMap roles;
  BodyTracks tracks;  // 30 Hz
  WorldTracks world;  // native frames, metres, Y up
  // The take's behaviours (find_behaviours on `tracks`, 30 Hz frames), computed once when the
  // take is loaded (~30 ms for a 38 s take); one covering the take when it holds one activity.
  BehaviourSegmentation behaviours;

  double native_fps() const { return take.fps; }
  int native_frame_count() const { return take.frame_count; }
  int frame30_count() const { return tracks.frame_count(); }
  double duration_s() const { return take.duration_s(); }
  // Native frame (0-based) nearest to 30 Hz frame `f` (clamped to the take).
  int native_frame(int frame30) const;
  // 30 Hz frame nearest to `seconds` (clamped to [0, frame30_count() - 1]).
  int frame30_at(double seconds) const;
};

// Loads a take, detects its roles, builds its tracks, forward kinematics and behaviours. Throws InputError
// ("PATH:LINE: ..." from the loader, or the missing roles) on anything it cannot use. Never
// writes to the take file.
std::shared_ptr<const LoadedTake> load_take_for_editor(const std::string& path,
                                                       const LoadOptions& options = {});

// [SECTION] Proposals ----------------------------------------------------------------------

// The limb rows of a method's proposals: each arm on its own, then both arms merged (the
// method's own output with `arm = 0`).
constexpr const char* kRowRightArm = "right_arm";
constexpr const char* kRowLeftArm = "left_arm";
constexpr const char* kRowMerged = "both";

struct ProposalRow {
  std::string limb;               // kRowRightArm, kRowLeftArm or kRowMerged
  // 30 Hz frames, ordered by start; Segment::type is the segment's motion type, shared by the
  // rows of one ProposalSet (compute_proposals types their segments together).
  std::vector<Segment> segments;
};

// What the heatmap panel draws for one limb of an LMA method (a copy of the parts of
// LmaLimbAnalysis the UI reads; the ensemble's per-candidate outputs are not kept).
struct LimbHeatmap {
  Limb limb = Limb::kRightArm;
  bool dense = false;                            // every band cell evaluated
  SegmentBand band;                              // D(a, b); NaN where not evaluated
  // What `band` holds, for the legend: "D(a,b)" (the deviation, lma-paper) or "score" (`lma`:
  // its pair score rescaled to [0, 1], 0 = the best candidate). Low = likely in both.
  std::string quantity = "D(a,b)";
  std::vector<float> start_smooth, end_smooth;   // smoothed row/column means (NaN where none)
  std::vector<int> start_minima, end_minima;     // kept boundaries (30 Hz frames)
  std::vector<int> candidate_frames;             // pruned search: candidate boundaries
};

// One method's latest proposals.
struct ProposalSet {
  std::string method;
  MethodParams params;              // resolved (every ParamSpec), as run
  std::vector<ProposalRow> rows;    // right arm, left arm, merged
  std::vector<LimbHeatmap> heatmaps;  // LMA methods: right arm, left arm; empty otherwise
  double compute_ms = 0.0;          // wall time of compute_proposals
  std::uint64_t generation = 0;     // EditorDocument request counter it answers

  const ProposalRow* row(const std::string& limb) const;
};

// Progress in [0, 1] and a short note ("right arm", "merging"); called on the worker thread.
using ProgressFn = std::function<void(float fraction, const char* stage)>;

// Runs `method` with `params` (overrides of its defaults) on each arm, then merges the arms
// as the method does, and for LMA methods keeps each arm's heatmap. `model` may be null for
// methods that do not need one. The rows' segments get their motion types (assign_motion_types
// over all rows at once: one motion has one type in every row). Returns an empty set with `method` filled when `cancel`
// becomes true (checked between stages). Throws InputError for an unknown method, a bad
// parameter, or a method's own refusal (e.g. an LMA method without a model).
ProposalSet compute_proposals(const LoadedTake& take, const EffortModel* model,
                              const std::string& method, const MethodParams& params,
                              const ProgressFn& progress = {},
                              const std::atomic<bool>* cancel = nullptr);

// Idle-time work after compute_proposals() with the same arguments, for `lma` in the pruned
// search: first the limb analyses at the speed thresholds within one slider step down or up
// where a limb's boundaries change, nearest first (speculate_lma_analyses: moving the slider
// there only decodes), then the range features of the candidates one step up (a superset of
// every threshold below it: moving the slider within that step only runs the nets). Nothing
// for other methods. Stops early when `cancel` becomes true. Throws InputError as
// compute_proposals().
struct WarmedWork {
  std::size_t analyses = 0;  // limb analyses computed and kept
  std::size_t ranges = 0;    // range features computed and kept
};
WarmedWork warm_proposals(const LoadedTake& take, const EffortModel* model, const std::string& method,
                          const MethodParams& params, const std::atomic<bool>* cancel = nullptr);

// [SECTION] Edits --------------------------------------------------------------------------

// A clip the animator accepted: a named span that becomes a state and a glTF clip.
struct AcceptedClip {
  int id = 0;            // unique in the document, never reused
  std::string name;      // editable; "clip_<id>" by default
  int start_frame30 = 0;  // adjusted bounds, 30 Hz frames, inclusive
  int end_frame30 = 0;
  std::string limb;      // the row it came from (right_arm, left_arm, both)
  std::string method;    // the method that proposed it
  double confidence = 0.0;
  bool has_effort = false;
  std::array<float, 12> effort{};  // as proposed (factor-major; see segmentation.h)
  // The document's motion type (DocumentEdits::types), -1 = none. A clip keeps the type it was
  // accepted with: proposals are typed over their whole row (the take's context), which a
  // handful of clips cannot give, and re-typing clips would move them under the animator's
  // names and states. The type of an accepted proposal is the one of a clip already accepted
  // from a proposal of the same method and proposal type (same method, limb and bounds), else
  // a new one: the proposals' type number when no clip has it and it has no name (a clip keeps
  // its proposal's colour), else DocumentEdits::next_type_id.
  int type = -1;
  // The animator named it (rename_clip); false for "clip_<id>" and for names given by its
  // type (name_type renames only these).
  bool own_name = false;
};

// A proposal the animator rejected; matched by method, row and bounds so a re-segmentation
// that proposes the same span again keeps it rejected.
struct RejectedProposal {
  std::string method;
  std::string limb;
  int start_frame30 = 0, end_frame30 = 0;
  bool operator==(const RejectedProposal& o) const {
    return method == o.method && limb == o.limb && start_frame30 == o.start_frame30 &&
           end_frame30 == o.end_frame30;
  }
};

// A motion type of the document: what the animator called it and how its state plays its
// variations.
struct DocumentType {
  std::string name;  // empty = unnamed ("type_<id>" in the state machine)
  VariationOrder order = VariationOrder::kSequence;
  bool operator==(const DocumentType& o) const { return name == o.name && order == o.order; }
};

// A transition of the document's state machine. States are the accepted clips, referred to
// by their stable ids here (so removing or reordering clips keeps transitions right); the
// condition is the export's (state_machine.h: on_end, an Effort element, a named event).
struct DocumentTransition {
  int from_clip = 0;  // AcceptedClip::id
  int to_clip = 0;
  TransitionCondition condition;
  bool suggested = false;  // made by suggest_transitions() rather than by hand
  bool operator==(const DocumentTransition& o) const {
    return from_clip == o.from_clip && to_clip == o.to_clip &&
           condition.kind == o.condition.kind && condition.value == o.condition.value &&
           suggested == o.suggested;
  }
};

// The animation state machine of the document: one state per accepted clip (named after the
// clip), or one per motion type whose clips are its variations (states_by_type); transitions
// between clips, and the entry state. EditorDocument::state_machine() turns it into the
// export's StateMachine.
struct DocumentStateMachine {
  int entry_clip = 0;  // AcceptedClip::id; 0 = the first clip in take order
  std::vector<DocumentTransition> transitions;
  bool states_by_type = false;  // group_states_by_type over the clips' types
};

// Parses condition_kind_name() ("on_end", "effort", "event"); false for anything else.
bool condition_kind_from_name(const std::string& name, ConditionKind& out);

// Everything an undo step restores.
struct DocumentEdits {
  std::vector<AcceptedClip> clips;  // ordered by start, then id
  std::vector<RejectedProposal> rejected;
  DocumentStateMachine state_machine;
  std::map<int, DocumentType> types;  // by type id; a type without an entry is unnamed, in sequence
  int next_clip_id = 1;
  int next_type_id = 0;  // above every type id used (ids are >= 0)
};

// [SECTION] Document -----------------------------------------------------------------------

class EditorDocument {
 public:
  EditorDocument() = default;

  // -- take --------------------------------------------------------------------------------
  // Replaces the document with a new one on `take` (proposals, edits and history cleared,
  // no project path), proposing with `method` (unsaved changes: none). The previous document
  // should have been saved by the caller.
  void reset(std::shared_ptr<const LoadedTake> take, const std::string& method = "velocity");
  bool has_take() const { return take_ != nullptr; }
  const LoadedTake* take() const { return take_.get(); }
  std::shared_ptr<const LoadedTake> shared_take() const { return take_; }

  // -- method parameters (not part of undo; changing them asks for new proposals) ----------
  const std::string& current_method() const { return current_method_; }
  void set_current_method(const std::string& method);
  // Overrides of the method's defaults as the parameters panel edits them.
  const MethodParams& method_params(const std::string& method) const;
  void set_method_param(const std::string& method, const std::string& name, double value);
  // Incremented by every change of method or parameters; a job carries the value it ran with.
  std::uint64_t params_generation() const { return params_generation_; }

  // -- proposals ---------------------------------------------------------------------------
  // Stores a method's proposals (replacing that method's previous ones). A set whose
  // generation is older than the one already stored for the method is ignored (returns false).
  bool set_proposals(ProposalSet set);
  const ProposalSet* proposals(const std::string& method) const;
  const std::map<std::string, ProposalSet>& all_proposals() const { return proposals_; }
  bool is_rejected(const std::string& method, const std::string& limb, const Segment& s) const;
  // Indices in (method, limb) of the proposals "accept all of this type" takes for proposal
  // `index`: those of its motion type, in take order, neither rejected nor overlapping (by
  // more than a boundary frame, as the export allows) an accepted clip or one taken before.
  // Empty when the proposal does not exist or has no type.
  std::vector<int> proposals_of_type(const std::string& method, const std::string& limb, int index) const;

  // -- behaviours of the open take (LoadedTake::behaviours); null without a take ----------
  const BehaviourSegmentation* behaviours() const { return take_ ? &take_->behaviours : nullptr; }

  // -- edits (each is one undo step; return false when nothing changed) --------------------
  // Accepts proposal `index` of (method, limb) as a new clip; returns its id, 0 when the
  // proposal does not exist. Accepting a rejected proposal un-rejects it.
  int accept_proposal(const std::string& method, const std::string& limb, int index);
  // Adds a clip on [start, end] (30 Hz, clamped to the take, at least 2 frames); returns its id.
  int add_clip(int start_frame30, int end_frame30, const std::string& name = "");
  // Accepts proposals_of_type(method, limb, index) as clips of one document type, in one undo
  // step; returns how many it accepted (0: nothing changed).
  int accept_all_of_type(const std::string& method, const std::string& limb, int index);
  bool reject_proposal(const std::string& method, const std::string& limb, int index);
  bool unreject_proposal(const std::string& method, const std::string& limb, int index);
  // Names are trimmed; an empty name or one already used by another clip is refused. The clip
  // then has a name of its own (AcceptedClip::own_name).
  bool rename_clip(int id, const std::string& name);
  // Names motion type `type` (trimmed, non-empty) and gives that name to its clips that have
  // no name of their own, in take order, made unique as add_clip does ("kick", "kick_2"...).
  // The editor offers it after the animator renames a clip of a type. Refused (false) for an
  // empty name or a type no clip has.
  bool name_type(int type, const std::string& name);
  // How the state of `type` picks its variation (states_by_type). False for a type no clip has.
  bool set_type_order(int type, VariationOrder order);
  // One state per motion type (true) or per clip (false).
  bool set_states_by_type(bool by_type);
  // Clamped to the take; refuses end < start + 1.
  bool set_clip_bounds(int id, int start_frame30, int end_frame30);
  // Also removes its transitions.
  bool remove_clip(int id);
  bool add_transition(const DocumentTransition& t);
  bool remove_transition(int index);
  bool set_transition(int index, const DocumentTransition& t);
  bool set_entry_clip(int id);
  // One "on_end" transition from each clip to the next in take order, unless a transition
  // between the two exists; suggested transitions that no longer join neighbours are dropped,
  // hand-made ones kept. Returns how many it added (0 and no undo step when nothing changed).
  int suggest_transitions();

  // The export's state machine: one state per clip in take order (state i plays clip i, named
  // after it), the document's transitions mapped from clip ids to state indices, the entry
  // clip as the initial state (the first clip when none is set). With states_by_type, then
  // group_states_by_type: one state per type, named after it (type_name), its clips its
  // variations in take order, in the type's order.
  StateMachine state_machine() const;
  // The clips as the export writes them (native frames, 1-based; id as segment id; type and
  // variation), in take order: state_machine()'s clip indices.
  std::vector<ExportClip> export_clips() const;

  // -- motion types ------------------------------------------------------------------------
  // The type's name, or "type_<type>" when it has none (as its state is named).
  std::string type_name(int type) const;
  const DocumentType* type(int type) const;  // null when it has no name or order set
  int type_clip_count(int type) const;

  const DocumentEdits& edits() const { return edits_; }
  const std::vector<AcceptedClip>& clips() const { return edits_.clips; }
  const AcceptedClip* clip(int id) const;
  // Index in clips() of the clip with `id`, or -1.
  int clip_index(int id) const;

  // -- undo / redo -------------------------------------------------------------------------
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  // Label of the step undo() / redo() would revert / replay ("Accept clip", "Rename clip").
  std::string undo_label() const;
  std::string redo_label() const;
  bool undo();
  bool redo();
  static constexpr std::size_t kMaxUndoSteps = 256;

  // -- view state: what the UI wants restored with the project (playhead, selection, camera)
  // as JSON object text the document stores without reading. Setting it does not dirty it.
  const std::string& view_json() const { return view_json_; }
  void set_view_json(std::string json_object) { view_json_ = std::move(json_object); }

  // -- dirty state, project file, autosave -------------------------------------------------
  // Revision counter: incremented by every edit, undo, redo or parameter change (new
  // proposals do not count: they are recomputed from the parameters).
  std::uint64_t revision() const { return revision_; }
  bool is_dirty() const { return revision_ != saved_revision_; }
  const std::string& project_path() const { return project_path_; }
  // Names the project file a first save writes (and where autosaves go) without saving.
  void set_project_path(const std::string& path);

  // The project JSON ("labanseg-project", version 1): the take path (absolute, and relative to
  // `project_path` when given), current method and parameters, proposals, edits.
  std::string to_project_json(const std::string& project_path = "") const;
  // Writes the project atomically to `path`, makes it the document's project path, marks the
  // document clean and deletes its autosave file. Throws InputError when it cannot write.
  void save_project(const std::string& path);
  // Opens a project: reads the JSON, loads its take (relative path first, then absolute),
  // restores parameters, proposals and edits. History is empty, the document clean. Throws
  // InputError "PATH: ..." for a malformed file (naming the field) or a take that cannot load.
  static EditorDocument open_project(const std::string& path);

  // Autosave file of this document: "<project>.autosave" beside a saved project, else
  // "<autosave_dir>/untitled-<hash of the take path>.lsproj.autosave".
  std::string autosave_path() const;
  // Writes the autosave file when the document changed since the last save or autosave.
  // Returns true when it wrote. Throws InputError when it cannot write.
  bool autosave();
  std::uint64_t autosaved_revision() const { return autosaved_revision_; }
  // Deletes this document's autosave file (after a clean save or a user's "discard").
  void discard_autosave() const;

  // Recovery: the autosave file a crashed session left for a project file or a take file
  // (as autosave_path() names it), when it exists and is newer than the project file.
  // Empty when there is nothing to recover.
  static std::string find_recovery(const std::string& project_path, const std::string& take_path);
  // Opens an autosave file like a project; the document keeps the project path recorded in
  // the autosave (if any), is dirty, and says recovered() until it is saved.
  static EditorDocument recover(const std::string& autosave_file);
  bool recovered() const { return recovered_; }

 private:
  void begin_edit(const char* label);
  void touch() { ++revision_; }
  void sort_clips();
  std::string unique_clip_name(const std::string& base, int except_id) const;
  const Segment* find_proposal(const std::string& method, const std::string& limb, int index) const;
  // The document type of proposal `s` of `method`: the type of a clip accepted from a proposal
  // of the same type in any of the method's rows (AcceptedClip::type), or -1 when no clip has
  // it (or `s` has no type).
  int accepted_type_of(const std::string& method, const Segment& s) const;
  // Inside an edit: the document type for a new type of proposals numbered `proposal_type`.
  int claim_type_id(int proposal_type);
  // Inside an edit: adds a clip for proposal `s` of type `type` (a document type or -1).
  int add_accepted(const std::string& method, const std::string& limb, const Segment& s, int type);
  static EditorDocument from_project_json(const std::string& text, const std::string& path,
                                          bool recovering);

  struct Step {
    std::string label;
    DocumentEdits edits;
  };

  std::shared_ptr<const LoadedTake> take_;
  std::string current_method_ = "velocity";
  std::map<std::string, MethodParams> params_;
  std::uint64_t params_generation_ = 0;
  std::map<std::string, ProposalSet> proposals_;
  DocumentEdits edits_;
  std::vector<Step> undo_, redo_;
  std::uint64_t revision_ = 0, saved_revision_ = 0, autosaved_revision_ = 0;
  std::string project_path_;
  std::string view_json_;
  bool recovered_ = false;
};

// Where untitled documents autosave: $LABANSEG_AUTOSAVE_DIR, else $XDG_STATE_HOME/labanseg,
// else $HOME/.local/state/labanseg, else the system temporary folder. Created on first use.
std::string autosave_dir();

}  // namespace labanseg
