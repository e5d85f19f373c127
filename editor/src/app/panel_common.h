// What the panels share: colours, the selected span, time formatting, anchors for tests.
// Private to labanseg_editor_panels.
#pragma once

#include <string>

#include <imgui.h>

#include "labanseg/editor_panels.h"

namespace labanseg::panels {

// Palette (RGBA as ImU32). Sides follow the DCC habit: left blue, right red-orange.
constexpr ImU32 kLeftColour = IM_COL32(74, 144, 226, 255);
constexpr ImU32 kRightColour = IM_COL32(232, 98, 62, 255);
constexpr ImU32 kMergedColour = IM_COL32(150, 120, 220, 255);
constexpr ImU32 kClipColour = IM_COL32(78, 186, 120, 255);
constexpr ImU32 kPlayheadColour = IM_COL32(255, 214, 64, 255);
constexpr ImU32 kSelectionColour = IM_COL32(255, 255, 255, 255);
constexpr ImU32 kRejectedColour = IM_COL32(95, 95, 100, 255);
constexpr ImU32 kMutedText = IM_COL32(160, 160, 170, 255);

// Colour of a proposal row ("right_arm", "left_arm", "both").
ImU32 row_colour(const std::string& limb);
// Motion types (Segment::type, AcceptedClip::type): eight hues an animator tells apart on a
// dark background, light enough for dark text, cycling beyond eight; `fallback` for -1.
ImU32 type_colour(int type, ImU32 fallback);
// Behaviour types (Behaviour::type): muted tones of their own, so that a behaviour is never
// mistaken for a motion type; labelled by letter ("A", "B", ... "Z", then "A2"...).
ImU32 behaviour_colour(int type);
std::string behaviour_label(int type);
// "right arm", "left arm", "both arms".
const char* row_label(const std::string& limb);
// Colour with its alpha scaled by `alpha` in [0, 1].
ImU32 with_alpha(ImU32 colour, float alpha);

// The span (30 Hz frames, inclusive) and Effort of what is selected, if anything.
struct SelectedSpan {
  bool valid = false;
  int start30 = 0, end30 = 0;
  std::string limb;  // row or clip limb; "" for a span
  const Segment* proposal = nullptr;     // when a proposal is selected
  const AcceptedClip* clip = nullptr;    // when a clip is selected
  bool has_effort = false;
  const std::array<float, 12>* effort = nullptr;
};
SelectedSpan selected_span(const EditorDocument& doc, const EditorUiState& ui);

// Selecting a span moves the playhead to its start; `play` also starts looping playback.
void select(EditorDocument& doc, EditorUiState& ui, const EditorSelection& selection, bool play);
// "Accept all of this type" on the selected proposal (EditorDocument::accept_all_of_type);
// selects the clip made from the selected proposal and says how many were accepted. Returns
// that count (0: nothing selected, no type, or nothing left to accept).
int accept_all_of_type(EditorDocument& doc, EditorUiState& ui);
// After the animator renamed clip `id`: when it has a motion type with clips still unnamed,
// remember to offer naming the type after it (EditorUiState::type_name_offer).
void offer_type_name(const EditorDocument& doc, EditorUiState& ui, int id);

// Clears a selection that no longer exists (after undo, re-segmentation).
void validate_selection(const EditorDocument& doc, EditorUiState& ui);

// "12.34 s" and "f 1481" (native frames, 1-based as in files).
std::string seconds_label(double s);
std::string native_frame_label(const LoadedTake& take, int frame30);

// Records the last item's rectangle as anchors[key].
void anchor_last_item(EditorUiState& ui, const std::string& key);
void anchor_rect(EditorUiState& ui, const std::string& key, ImVec2 min, ImVec2 max);

// Begins a panel window: with auto layout at the given rectangle (fractions of the area below
// the menu bar), otherwise a normal window. Always call ImGui::End() after.
bool begin_panel(const char* title, EditorUiState& ui, float fx0, float fy0, float fx1, float fy1);

// A centred grey message for a panel with nothing to show.
void empty_message(const char* text);

}  // namespace labanseg::panels
