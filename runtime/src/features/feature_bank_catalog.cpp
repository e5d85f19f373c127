// The feature bank's permutations: names, specs and the index order (feature_bank_catalog.h).
#include "feature_bank_catalog.h"

#include <string_view>

namespace labanseg {

using feature_bank_detail::CatalogEntry;
using feature_bank_detail::FeatureKind;

namespace {

constexpr const char* kPointNames[] = {"proximal",   "middle",     "distal", "head", "pelvis",
                                       "upper_bone", "lower_bone", "reach",  "limb"};
constexpr const char* kSignalNames[] = {"position",
                                        "velocity",
                                        "acceleration",
                                        "jerk",
                                        "curvature",
                                        "kinetic",
                                        "displacement",
                                        "path_deviation",
                                        "middle_angle",
                                        "middle_angular_velocity",
                                        "middle_angular_acceleration",
                                        "extension_velocity",
                                        "distal_angular_speed",
                                        "reach_elevation",
                                        "distal_head_distance",
                                        "distal_pelvis_distance"};
constexpr const char* kComponentNames[] = {"x", "y", "z", "magnitude", "value", "squared"};
constexpr const char* kWeightingNames[] = {"uniform", "falling", "rising", "middle", "edges"};
constexpr const char* kReductionNames[] = {"mean", "sum", "std", "max", "min"};
static_assert(sizeof(kPointNames) / sizeof(*kPointNames) == int(FeaturePoint::kCount), "");
static_assert(sizeof(kSignalNames) / sizeof(*kSignalNames) == int(FeatureSignal::kCount), "");
static_assert(sizeof(kComponentNames) / sizeof(*kComponentNames) == int(FeatureComponent::kCount),
              "");
static_assert(sizeof(kWeightingNames) / sizeof(*kWeightingNames) == int(FeatureWeighting::kCount),
              "");
static_assert(sizeof(kReductionNames) / sizeof(*kReductionNames) == int(FeatureReduction::kCount),
              "");

template <typename E, std::size_t N>
const char* name_of(const char* const (&names)[N], E value) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : "unknown";
}

// Parses one dot-separated part of a feature name into an enum; false when unknown.
template <typename E, std::size_t N>
bool parse_part(const char* const (&names)[N], std::string_view part, E& out) {
  for (std::size_t i = 0; i < N; ++i) {
    if (part == names[i]) {
      out = static_cast<E>(i);
      return true;
    }
  }
  return false;
}

constexpr FeatureReduction kChannelReductions[] = {FeatureReduction::kMean, FeatureReduction::kSum,
                                                   FeatureReduction::kStd, FeatureReduction::kMax,
                                                   FeatureReduction::kMin};

void add(std::vector<CatalogEntry>& list, FeaturePoint point, FeatureSignal signal,
         FeatureComponent component, FeatureWeighting weighting, FeatureReduction reduction,
         FeatureKind kind, int channel, int point_index, int axis) {
  CatalogEntry e;
  e.spec = FeatureSpec{point, signal, component, weighting, reduction};
  e.kind = kind;
  e.channel = static_cast<std::int16_t>(channel);
  e.point = static_cast<std::int8_t>(point_index);
  e.axis = static_cast<std::int8_t>(axis);
  list.push_back(e);
}

// The 25 features of one channel: weighting-major, then mean, sum, std, max, min.
void add_channel(std::vector<CatalogEntry>& list, FeaturePoint point, FeatureSignal signal,
                 FeatureComponent component, int channel) {
  for (int w = 0; w < feature_bank_detail::kWeightingCount; ++w) {
    for (FeatureReduction r : kChannelReductions) {
      const bool extremum = r == FeatureReduction::kMax || r == FeatureReduction::kMin;
      add(list, point, signal, component, static_cast<FeatureWeighting>(w), r,
          extremum ? FeatureKind::kExtremum : FeatureKind::kMoment, channel, 0, 0);
    }
  }
}

// The 82 range-dependent features of point `p` (order documented in the header).
void add_range_features(std::vector<CatalogEntry>& list, FeaturePoint point, int p) {
  using R = FeatureReduction;
  const FeatureWeighting uniform = FeatureWeighting::kUniform;
  for (int axis = 0; axis < 3; ++axis) {
    const auto component = static_cast<FeatureComponent>(axis);
    for (int w = 0; w < feature_bank_detail::kWeightingCount; ++w) {
      const auto weighting = static_cast<FeatureWeighting>(w);
      add(list, point, FeatureSignal::kDisplacement, component, weighting, R::kMean,
          FeatureKind::kDisplacement, 0, p, axis);
      add(list, point, FeatureSignal::kDisplacement, component, weighting, R::kSum,
          FeatureKind::kDisplacement, 0, p, axis);
      add(list, point, FeatureSignal::kDisplacement, component, weighting, R::kMax,
          FeatureKind::kDisplacementExtremum, 0, p, axis);
      add(list, point, FeatureSignal::kDisplacement, component, weighting, R::kMin,
          FeatureKind::kDisplacementExtremum, 0, p, axis);
    }
  }
  for (int w = 0; w < feature_bank_detail::kWeightingCount; ++w) {
    for (R r : {R::kMean, R::kSum}) {
      add(list, point, FeatureSignal::kDisplacement, FeatureComponent::kSquared,
          static_cast<FeatureWeighting>(w), r, FeatureKind::kDisplacementSquared, 0, p, 0);
    }
  }
  add(list, point, FeatureSignal::kDisplacement, FeatureComponent::kMagnitude, uniform, R::kMax,
      FeatureKind::kDisplacementMax, 0, p, 0);
  for (int w = 0; w < feature_bank_detail::kWeightingCount; ++w) {
    for (R r : {R::kMean, R::kSum}) {
      add(list, point, FeatureSignal::kPathDeviation, FeatureComponent::kSquared,
          static_cast<FeatureWeighting>(w), r, FeatureKind::kDeviationSquared, 0, p, 0);
    }
  }
  add(list, point, FeatureSignal::kPathDeviation, FeatureComponent::kValue, uniform, R::kMax,
      FeatureKind::kDeviationMax, 0, p, 0);
}

std::vector<CatalogEntry> build_catalog() {
  using namespace feature_bank_detail;
  std::vector<CatalogEntry> list;
  list.reserve(kFeatureCount);
  const FeatureSignal vector_signals[] = {FeatureSignal::kPosition, FeatureSignal::kVelocity,
                                          FeatureSignal::kAcceleration, FeatureSignal::kJerk};
  for (int p = 0; p < kPointCount; ++p) {
    const auto point = static_cast<FeaturePoint>(p);
    for (int s = 0; s < 4; ++s) {
      for (int c = 0; c < 4; ++c) {
        add_channel(list, point, vector_signals[s], static_cast<FeatureComponent>(c),
                    point_channel(p, 4 * s + c));
      }
    }
    add_channel(list, point, FeatureSignal::kCurvature, FeatureComponent::kValue,
                point_channel(p, kCurvatureSlot));
    add_channel(list, point, FeatureSignal::kKinetic, FeatureComponent::kValue,
                point_channel(p, kKineticSlot));
    add_range_features(list, point, p);
  }
  for (int k = 0; k < kLimbChannels; ++k) {
    const auto signal =
        static_cast<FeatureSignal>(static_cast<int>(FeatureSignal::kMiddleAngle) + k);
    add_channel(list, FeaturePoint::kLimb, signal, FeatureComponent::kValue, limb_channel(k));
  }
  return list;
}

}  // namespace

namespace feature_bank_detail {
const std::vector<CatalogEntry>& feature_catalog() {
  static const std::vector<CatalogEntry> catalog = build_catalog();
  return catalog;
}
}  // namespace feature_bank_detail

const char* feature_point_name(FeaturePoint point) {
  return name_of(kPointNames, point);
}
const char* feature_signal_name(FeatureSignal signal) {
  return name_of(kSignalNames, signal);
}
const char* feature_component_name(FeatureComponent component) {
  return name_of(kComponentNames, component);
}
const char* feature_weighting_name(FeatureWeighting weighting) {
  return name_of(kWeightingNames, weighting);
}
const char* feature_reduction_name(FeatureReduction reduction) {
  return name_of(kReductionNames, reduction);
}

int FeatureBank::feature_count() {
  return feature_bank_detail::kFeatureCount;
}

FeatureSpec FeatureBank::feature_spec(int index) {
  if (index < 0 || index >= feature_count()) return FeatureSpec{};
  return feature_bank_detail::feature_catalog()[static_cast<std::size_t>(index)].spec;
}

std::string FeatureBank::feature_name(int index) {
  if (index < 0 || index >= feature_count()) return std::string();
  const FeatureSpec s = feature_spec(index);
  std::string name = feature_point_name(s.point);
  for (const char* part :
       {feature_signal_name(s.signal), feature_component_name(s.component),
        feature_weighting_name(s.weighting), feature_reduction_name(s.reduction)}) {
    name += '.';
    name += part;
  }
  return name;
}

int FeatureBank::find_feature(std::string_view name) {
  std::string_view parts[5];
  for (int i = 0; i < 5; ++i) {
    const std::size_t dot = name.find('.');
    if ((dot == std::string_view::npos) != (i == 4)) return -1;
    parts[i] = name.substr(0, dot);
    name = dot == std::string_view::npos ? std::string_view() : name.substr(dot + 1);
  }
  FeatureSpec s;
  if (!parse_part(kPointNames, parts[0], s.point) ||
      !parse_part(kSignalNames, parts[1], s.signal) ||
      !parse_part(kComponentNames, parts[2], s.component) ||
      !parse_part(kWeightingNames, parts[3], s.weighting) ||
      !parse_part(kReductionNames, parts[4], s.reduction)) {
    return -1;
  }
  const auto& catalog = feature_bank_detail::feature_catalog();
  for (std::size_t i = 0; i < catalog.size(); ++i) {
    const FeatureSpec& c = catalog[i].spec;
    if (c.point == s.point && c.signal == s.signal && c.component == s.component &&
        c.weighting == s.weighting && c.reduction == s.reduction) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

bool FeatureBank::feature_scans_range(int index) {
  if (index < 0 || index >= feature_count()) return false;
  const FeatureKind kind =
      feature_bank_detail::feature_catalog()[static_cast<std::size_t>(index)].kind;
  return kind == FeatureKind::kDisplacementMax || kind == FeatureKind::kDeviationMax;
}

}  // namespace labanseg
