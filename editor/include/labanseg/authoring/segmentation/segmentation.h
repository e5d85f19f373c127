// What every segmentation method produces and how methods are described, so that the
// evaluation harness, the tuner, the CLI and the editor treat all methods alike
// (lma, lma-paper, velocity, kcs, pca, grid, random).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "labanseg/authoring/io/body_tracks.h"
#include "labanseg/runtime/effort_model.h"

namespace labanseg {

// One proposed motion. Frames are inclusive.
struct Segment {
  int start_frame30 = 0;  // 30 Hz classifier frames (index into BodyTracks)
  int end_frame30 = 0;
  std::string limb = "both";  // "right_arm", "left_arm", "right_leg", "left_leg" or "both" (merged)
  double confidence = 0.0;    // in [0, 1]; higher = more sure
  bool has_effort = false;
  // Effort outputs: factor-major (Space, Time, Weight, Flow) x (indulging, neutral, condensing).
  std::array<float, 12> effort{};
  // Motion type (motion_types.h): segments of one type are instances of one motion (eight
  // kicks); -1 = not grouped. The Effort of each instance stays its own.
  int type = -1;
  double type_similarity = 0.0;  // in [0, 1]: how close the segment lies to its type's centre
};

// A candidate segment a method considered, with the score it gave it (the pair-AUC
// diagnostic of the evaluation harness asks whether the score predicts a manual span).
struct ScoredPair {
  int start_frame30 = 0;  // 30 Hz frames, inclusive
  int end_frame30 = 0;
  double score = 0.0;  // higher = more likely a true segment; any finite scale
};

// A method's tunable parameters by name (e.g. "min_speed" -> 0.3). Units are the method's
// own and documented with its ParamSpec.
using MethodParams = std::map<std::string, double>;

// A parameter of a method.
struct ParamSpec {
  std::string name;
  double default_value = 0.0;
  double min_value = 0.0;
  double max_value = 0.0;
  double step = 0.0;  // initial grid step of the descent
  std::string unit;   // "s", "frames", "body units/s", ...
  std::string help;
  // True for a granularity parameter the grid descent moves; false for a structural choice
  // (limb count, random seed) that stays at its given value while tuning.
  bool tuned = true;
};

// What a method gets besides the tracks: the take (for methods that read whole skeletons)
// and its roles. `take` may be null (synthetic tracks); methods that need it say so.
struct SegmentationInput {
  const Take* take = nullptr;
  const BodyTracks* tracks = nullptr;
  const EffortModel* effort_model = nullptr;  // the LMA methods need one; others ignore it
  int threads = 1;                            // worker threads a method may use
  // The same take is segmented again and again with other parameters (the editor, the tuner):
  // a method may keep per-track intermediate results for the next call (`lma`: its range
  // features). The results are the same; only time and memory change.
  bool repeated = false;
};

class SegmentationMethod {
 public:
  virtual ~SegmentationMethod() = default;
  virtual std::string name() const = 0;         // as given to --method
  virtual std::string description() const = 0;  // one line, with the paper it follows
  virtual std::vector<ParamSpec> params() const = 0;
  // Segments of the whole take, ordered by start. Never NaN; throws InputError on input the
  // method cannot handle (say why). `params` holds every ParamSpec (see resolve_params).
  virtual std::vector<Segment> segment(const SegmentationInput& input,
                                       const MethodParams& params) const = 0;
  // Every candidate segment the method scored on its way to the segments, for the pair-AUC
  // diagnostic. Empty (the default) when the method has no such notion.
  virtual std::vector<ScoredPair> candidate_pairs(const SegmentationInput& /*input*/,
                                                  const MethodParams& /*params*/) const {
    return {};
  }
};

// Defaults of every ParamSpec, overridden by `overrides`. Throws InputError for an unknown
// name or a value outside [min_value, max_value].
MethodParams resolve_params(const SegmentationMethod& method, const MethodParams& overrides);

// The registry: every method by name ("velocity", "kcs", "pca", "grid", "random", ...).
// Returns nullptr for an unknown name.
std::unique_ptr<SegmentationMethod> make_method(const std::string& name);
std::vector<std::string> method_names();
// True for the methods that need an Effort model and draw a heatmap ("lma", "lma-paper").
bool method_needs_effort_model(const std::string& method);

// One process-lifetime instance of the method `name` (nullptr for an unknown name), for callers
// that segment the same take again and again with other parameters (the editor's parameter
// panel, the tuner): a method that caches its costly per-take analysis (`lma` keeps its limbs'
// ensemble runs, keyed by take and by the parameters they depend on) answers a decoder-only
// change from that cache. Methods are safe to call from several threads at once.
const SegmentationMethod* shared_method(const std::string& name);

}  // namespace labanseg
